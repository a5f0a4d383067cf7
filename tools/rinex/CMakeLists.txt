# gpsatt-rinex: RINEX 3 observation (one file an antenna) and navigation
# files -> the receiver's HAL packet stream (host tool, docs/rinex.md). It
# shares the RINEX calendar and LLI mapping with the simulator's writer.
add_library(gpsatt_rinex STATIC rinex_reader.cpp stream.cpp)
gpsatt_host_code(gpsatt_rinex)
target_link_libraries(gpsatt_rinex PUBLIC gpsatt_hal gpsatt_sim Eigen3::Eigen)

add_executable(gpsatt-rinex main.cpp)
gpsatt_host_code(gpsatt-rinex)
target_link_libraries(gpsatt-rinex PRIVATE gpsatt_rinex)
