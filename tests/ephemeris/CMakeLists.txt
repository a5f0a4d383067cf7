gpsatt_add_test(ephemeris SOURCES test_ephemeris.cpp)
