# The app unit: the FlightModule's unit tests (flight, every target) and the
# end-to-end chain checks (host: simulator -> pipe -> gpsatt-fsw -> gpsatt-tm).
gpsatt_add_test(app SOURCES test_params.cpp module_fixture.cpp test_flight_module.cpp test_epoch_gaps.cpp test_health.cpp
  test_health_stream.cpp test_table_commands.cpp test_fdir.cpp test_fdir_thresholds.cpp LIBS gpsatt_hal_tm)

if(GPSATT_HOST_PROGRAMS)
  foreach(check exact noise)
    if(check STREQUAL "exact")
      set(mode exact)
    else()
      set(mode crb)
    endif()
    add_test(NAME chain_${check}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_chain.sh ${CMAKE_BINARY_DIR}/bin
              ${CMAKE_CURRENT_SOURCE_DIR}/chain-${check}.toml
              ${CMAKE_CURRENT_SOURCE_DIR}/chain-params.toml
              ${CMAKE_CURRENT_BINARY_DIR}/chain-${check} ${mode})
    set_tests_properties(chain_${check} PROPERTIES LABELS "integration;host" TIMEOUT 600)
  endforeach()
endif()

# The parameter table against docs/parameters.md, config/params/default.toml
# and the host parameter file's reader (host: the reader is host code).
if(GPSATT_HOST_PROGRAMS)
  gpsatt_add_test(app_param_docs SOURCES test_param_docs.cpp LIBS gpsatt_fsw_host HOST_ONLY)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/param_docs)
  target_compile_definitions(test_app_param_docs PRIVATE
    GPSATT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GPSATT_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/param_docs")
endif()

# What needs the simulator's geometry (host only).
gpsatt_add_test(app_sim SOURCES test_flight_module_sim.cpp test_flight_module_formats.cpp test_nv.cpp LIBS gpsatt_sim gpsatt_hal_tm HOST_ONLY)
