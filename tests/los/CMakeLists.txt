gpsatt_add_test(los SOURCES test_los.cpp)
