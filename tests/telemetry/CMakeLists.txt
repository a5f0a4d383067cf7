gpsatt_add_test(telemetry SOURCES test_telemetry.cpp)
