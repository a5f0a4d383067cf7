gpsatt_add_test(modes SOURCES test_mode_machine.cpp)
