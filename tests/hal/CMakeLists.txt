# HAL tests. Flight side (codec, decoder, ring and semihosting links, clock)
# runs on every target; the host link drivers on the host only.
add_library(gpsatt_hal_samples STATIC samples.cpp)
target_link_libraries(gpsatt_hal_samples PUBLIC gpsatt_hal)
target_include_directories(gpsatt_hal_samples PUBLIC ${PROJECT_SOURCE_DIR})

gpsatt_add_test(hal SOURCES
  test_crc16.cpp
  test_codec.cpp
  test_decoder.cpp
  test_flight_links.cpp
  LIBS gpsatt_hal_samples gpsatt_hal)

gpsatt_add_test(hal_host SOURCES test_host_link.cpp LIBS gpsatt_hal_host HOST_ONLY)
