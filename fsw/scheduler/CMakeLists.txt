target_sources(gpsatt_fsw PRIVATE scheduler.cpp)
