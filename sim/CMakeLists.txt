# The ground simulation harness (host only; independent of fsw/).
# gpsatt_sim: the models (one file each); gpsatt-sim: the command.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

add_library(gpsatt_sim STATIC
  time_frames.cpp
  kepler.cpp
  constellation.cpp
  broadcast_ephemeris.cpp
  rng.cpp
  legendre.cpp
  multipath.cpp
  reflectors.cpp
  pcv.cpp
  antenna_fields.cpp
  attitude.cpp
  attitude_profile.cpp
  visibility.cpp
  measurement.cpp
  scenario.cpp
  scenario_world.cpp
  simulator.cpp
  truth_writer.cpp
  packet_writer.cpp
  rinex_writer.cpp
  faults_spec.cpp
  faults.cpp
  faults_link.cpp
  faults_reset.cpp)
gpsatt_host_code(gpsatt_sim)
target_link_libraries(gpsatt_sim PUBLIC Eigen3::Eigen gpsatt_hal PRIVATE PkgConfig::TOMLPP)

add_executable(gpsatt-sim main.cpp)
gpsatt_host_code(gpsatt-sim)
target_link_libraries(gpsatt-sim PRIVATE gpsatt_sim gpsatt_hal_host)
