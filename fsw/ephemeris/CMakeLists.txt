target_sources(gpsatt_fsw PRIVATE ephemeris.cpp)
