target_sources(gpsatt_fsw PRIVATE mode_machine.cpp)
