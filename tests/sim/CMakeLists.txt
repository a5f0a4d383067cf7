# The simulator's models, one test file each (host only).
gpsatt_add_test(sim SOURCES
  test_time_frames.cpp
  test_kepler.cpp
  test_constellation.cpp
  test_broadcast_ephemeris.cpp
  test_rng.cpp
  test_legendre.cpp
  test_multipath.cpp
  test_reflectors.cpp
  test_attitude_profile.cpp
  test_scenario_world.cpp
  test_attitude.cpp
  test_visibility.cpp
  test_measurement.cpp
  test_scenario.cpp
  test_simulator.cpp
  test_packet_writer.cpp
  test_faults_spec.cpp
  test_faults.cpp
  test_receiver_formats.cpp
  LIBS gpsatt_sim HOST_ONLY)
if(TARGET test_sim)
  target_compile_definitions(test_sim PRIVATE GPSATT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The command end to end (exit status, error line, outputs, replay).
if(TARGET gpsatt-sim)
  add_test(NAME sim_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.sh $<TARGET_FILE:gpsatt-sim>
                                ${CMAKE_CURRENT_BINARY_DIR}/cli)
  set_tests_properties(sim_cli PROPERTIES LABELS "unit;host")
endif()
