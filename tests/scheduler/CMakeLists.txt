gpsatt_add_test(scheduler SOURCES test_scheduler.cpp)
