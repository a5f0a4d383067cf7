# Integration checks of the host programs (label integration, host only).
if(GPSATT_HOST_PROGRAMS AND TARGET gpsatt-fsw)
  add_test(NAME fsw_params_file_is_checked
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_params_file.py
      --fsw $<TARGET_FILE:gpsatt-fsw>
      --default ${CMAKE_CURRENT_SOURCE_DIR}/../../config/params/default.toml
      --loader ${CMAKE_CURRENT_SOURCE_DIR}/../../fsw/app/host/params_file.cpp
      --work ${CMAKE_CURRENT_BINARY_DIR}/params_file)
  set_tests_properties(fsw_params_file_is_checked PROPERTIES LABELS "integration;host")
endif()
