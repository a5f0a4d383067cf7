target_sources(gpsatt_fsw PRIVATE telemetry.cpp)
target_link_libraries(gpsatt_fsw PUBLIC gpsatt_hal)
