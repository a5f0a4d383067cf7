target_sources(gpsatt_fsw PRIVATE mlp.cpp mlp_fit.cpp calibrator.cpp)
