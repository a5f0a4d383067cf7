# The processor-in-the-loop comparison (docs/pil.md). The PIL run itself
# needs the host programs and the cortex-m7 image from two build trees, so it
# is a step of .ci/run (tools/gpsatt pil --check config/scenarios/pil-short.toml);
# here, on the host, the comparison's own test: it must fail on a difference.
if(GPSATT_HOST_PROGRAMS)
  if(EXISTS /usr/bin/python3)
    set(pil_python /usr/bin/python3)
  else()
    find_package(Python3 REQUIRED COMPONENTS Interpreter)
    set(pil_python ${Python3_EXECUTABLE})
  endif()
  add_test(NAME pil_comparison_fails_beyond_its_tolerance
    COMMAND ${pil_python} ${CMAKE_CURRENT_SOURCE_DIR}/test_pil_compare.py
            ${CMAKE_CURRENT_SOURCE_DIR}/pil_compare.py)
  set_tests_properties(pil_comparison_fails_beyond_its_tolerance PROPERTIES LABELS "pil;host")
endif()
