target_sources(gpsatt_fsw PRIVATE attitude.cpp jacobi.cpp)
