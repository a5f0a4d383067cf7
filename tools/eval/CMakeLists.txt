# gpsatt-eval: the evaluation (docs/evaluation.md). Host code; it shares no
# math with fsw/ (it is the independent check on the flight code).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GPSATT_EVAL_TOML REQUIRED IMPORTED_TARGET tomlplusplus)

add_library(gpsatt_eval STATIC
  csv_table.cpp
  figures.cpp
  run_data.cpp
  thesis.cpp
  report.cpp)
gpsatt_host_code(gpsatt_eval)
target_link_libraries(gpsatt_eval PUBLIC Eigen3::Eigen PkgConfig::GPSATT_EVAL_TOML)

add_executable(gpsatt-eval main.cpp)
gpsatt_host_code(gpsatt-eval)
target_link_libraries(gpsatt-eval PRIVATE gpsatt_eval)
