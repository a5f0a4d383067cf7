# Checks of the flight rules, run as CTest tests (label "rules").
#  symbol_audit           the flight libraries reference no heap, exception,
#                         guard, atexit or RTTI symbol
#  symbol_audit_selftest  the audit fails on a deliberately bad object
#  stack_report           no flight frame over budget, none dynamic
#  stack_report_selftest  the check fails on a deliberately bad object
#  footprint              (cortex-m7, label footprint) the flight image's
#                         text+data and data+bss within config/budgets.toml
#  footprint_selftest     the footprint check fails over a tiny budget
#                         (both defined by gpsatt_target_rules(), below)
#  file_sizes             no file in fsw/ or hal/ over 400 lines, but for the
#                         dated entries of file_sizes_allowed.txt
#  file_sizes_selftest    the check names offenders (over a 100-line limit)
#  ground_only            the flight libraries define none of the ground-only
#                         telemetry checks (gpsatt_hal_tm)
#  ground_only_selftest   the check finds them in gpsatt_hal_tm
#  enum_names             every enumeration's name table (hal/enum_names.hpp)
#                         names its enumerators, in order, in kebab case
#  enum_names_selftest    the check flags every table of enum_names_bad/
if(EXISTS /usr/bin/python3)
  set(GPSATT_PYTHON /usr/bin/python3)
else()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(GPSATT_PYTHON ${Python3_EXECUTABLE})
endif()

get_property(flight_targets GLOBAL PROPERTY GPSATT_FLIGHT_TARGETS)
set(flight_libs "")
set(flight_objdirs "")
foreach(t ${flight_targets})
  list(APPEND flight_libs $<TARGET_FILE:${t}>)
  get_target_property(bdir ${t} BINARY_DIR)
  list(APPEND flight_objdirs ${bdir}/CMakeFiles/${t}.dir)
endforeach()

add_test(NAME symbol_audit
  COMMAND ${GPSATT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.py ${CMAKE_NM} ${flight_libs})
add_test(NAME stack_report
  COMMAND ${GPSATT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_stack.py
          ${PROJECT_SOURCE_DIR}/config/budgets.toml ${flight_objdirs})

# The deliberately bad objects: built with exceptions and RTTI on, never linked.
add_library(gpsatt_rules_bad STATIC bad_object.cpp)
target_compile_options(gpsatt_rules_bad PRIVATE -O0)
add_test(NAME symbol_audit_selftest
  COMMAND ${GPSATT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.py --expect-violations
          ${CMAKE_NM} $<TARGET_FILE:gpsatt_rules_bad>)

add_library(gpsatt_rules_bad_stack STATIC bad_stack.cpp)
target_compile_options(gpsatt_rules_bad_stack PRIVATE -fstack-usage)
add_test(NAME stack_report_selftest
  COMMAND ${GPSATT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_stack.py --expect-violations
          ${PROJECT_SOURCE_DIR}/config/budgets.toml
          ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/gpsatt_rules_bad_stack.dir)

add_test(NAME file_sizes
  COMMAND ${GPSATT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_file_sizes.py
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/file_sizes_allowed.txt)
add_test(NAME file_sizes_selftest
  COMMAND ${GPSATT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_file_sizes.py --expect-violations
          --limit 100 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/file_sizes_allowed.txt)

add_test(NAME ground_only
  COMMAND ${GPSATT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_ground_only.py ${CMAKE_NM}
          $<TARGET_FILE:gpsatt_hal> $<TARGET_FILE:gpsatt_fsw>)
add_test(NAME ground_only_selftest
  COMMAND ${GPSATT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_ground_only.py --expect-violations
          ${CMAKE_NM} $<TARGET_FILE:gpsatt_hal_tm>)

add_test(NAME enum_names
  COMMAND ${GPSATT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_enum_names.py
          ${PROJECT_SOURCE_DIR}/fsw ${PROJECT_SOURCE_DIR}/hal)
add_test(NAME enum_names_selftest
  COMMAND ${GPSATT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_enum_names.py --expect-violations
          ${CMAKE_CURRENT_SOURCE_DIR}/enum_names_bad)

set_tests_properties(symbol_audit stack_report symbol_audit_selftest stack_report_selftest
  file_sizes file_sizes_selftest ground_only ground_only_selftest enum_names enum_names_selftest
  PROPERTIES LABELS "rules")

# Target-specific checks (the cortex-m7 footprint) come from the toolchain's
# own module when it defines one.
# Everything the rule checks read, as one target: `tools/gpsatt test` builds
# only this in the host-release tree.
add_custom_target(gpsatt_rule_subjects)
add_dependencies(gpsatt_rule_subjects ${flight_targets} gpsatt_rules_bad gpsatt_rules_bad_stack)

if(COMMAND gpsatt_target_rules)
  gpsatt_target_rules()
endif()
