# Integration checks of the host programs (label integration, host only).
if(GPSATT_HOST_PROGRAMS AND TARGET gpsatt-fsw)
  set(_src ${CMAKE_CURRENT_SOURCE_DIR}/../..)
  add_test(NAME fsw_params_file_is_checked
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_params_file.py
      --fsw $<TARGET_FILE:gpsatt-fsw>
      --default ${_src}/config/params/default.toml
      --loader ${_src}/fsw/app/host/params_file.cpp
      --params-hpp ${_src}/fsw/app/params.hpp
      --lm-hpp ${_src}/fsw/calib/levenberg_marquardt.hpp
      --work ${CMAKE_CURRENT_BINARY_DIR}/params_file)
  set_tests_properties(fsw_params_file_is_checked PROPERTIES LABELS "integration;host")
endif()
