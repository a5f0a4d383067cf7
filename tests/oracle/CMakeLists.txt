# RTKLIB as a test oracle (issue 15 item 5; tools/gpsatt test --rtklib, docs/ambiguity.md):
# built only when GPSATT_RTKLIB_INCLUDE names the src/ directory of `apt-get source rtklib`
# (rtklib.h; Debian's librtklib-dev ships libRTKLib.so without it). Test only: nothing of
# RTKLIB is linked into a flight target.
if(GPSATT_RTKLIB_INCLUDE AND GPSATT_HOST_PROGRAMS)
  find_library(GPSATT_RTKLIB_LIBRARY RTKLib PATHS /usr/lib REQUIRED)
  gpsatt_add_test(rtklib_oracle SOURCES test_rtklib_ephemeris.cpp
                  LIBS gpsatt_sim ${GPSATT_RTKLIB_LIBRARY} HOST_ONLY)
  target_include_directories(test_rtklib_oracle PRIVATE ${GPSATT_RTKLIB_INCLUDE})
  # The defines Debian's libRTKLib.so was built with (RTKLib.pri), so that the
  # header's structures match the library's.
  target_compile_definitions(test_rtklib_oracle PRIVATE GPSATT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             ENAGLO ENAQZS ENAGAL ENACMP ENAIRN NFREQ=5 NEXOBS=3)
  set_tests_properties(rtklib_oracle PROPERTIES LABELS "oracle;host")
endif()

# RTKLIB's moving base (rnx2rtkp) on the simulator's RINEX against the truth, with and without
# the thesis multipath, and against the flight module's raw attitude of the format-1 twin
# (telemetry) times the body baseline; RTKLIB's own test data through gpsatt-rinex
# (check_rtklib_movingbase.py; docs/ambiguity.md "RTKLIB moving base").
if(GPSATT_RTKLIB_INCLUDE AND GPSATT_HOST_PROGRAMS AND TARGET gpsatt-sim AND TARGET gpsatt-rinex
   AND TARGET gpsatt-fsw AND TARGET gpsatt-tm)
  add_test(NAME rtklib_movingbase
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_rtklib_movingbase.py
      --sim $<TARGET_FILE:gpsatt-sim> --reader $<TARGET_FILE:gpsatt-rinex>
      --fsw $<TARGET_FILE:gpsatt-fsw> --tm $<TARGET_FILE:gpsatt-tm>
      --scenario-tool ${PROJECT_SOURCE_DIR}/tools/scenario_tool.py
      --rtklib-src ${GPSATT_RTKLIB_INCLUDE}/..
      --work ${CMAKE_CURRENT_BINARY_DIR}/movingbase
      --report ${CMAKE_CURRENT_BINARY_DIR}/movingbase/report.json)
  set_tests_properties(rtklib_movingbase PROPERTIES LABELS "oracle;host" TIMEOUT 300)
endif()
