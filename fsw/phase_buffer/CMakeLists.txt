target_sources(gpsatt_fsw PRIVATE phase_buffer.cpp)
