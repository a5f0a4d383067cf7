# gpsatt-tm: telemetry packets -> CSV files (host tool).
add_library(gpsatt_tm_lib STATIC tm_csv.cpp icd_tables.cpp ground_commands.cpp)
gpsatt_host_code(gpsatt_tm_lib)
target_link_libraries(gpsatt_tm_lib PUBLIC gpsatt_hal_host gpsatt_hal_tm)

add_executable(gpsatt-tm main.cpp)
gpsatt_host_code(gpsatt-tm)
target_link_libraries(gpsatt-tm PRIVATE gpsatt_tm_lib)
