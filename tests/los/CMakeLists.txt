gpsatt_add_test(los SOURCES test_los.cpp test_los_errors.cpp test_los_baselines.cpp)
