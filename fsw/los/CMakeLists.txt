target_sources(gpsatt_fsw PRIVATE los.cpp)
