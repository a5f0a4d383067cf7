# HAL tests. Flight side (codec, decoder, ring and semihosting links, clock)
# runs on every target; the host link drivers on the host only.
add_library(gpsatt_hal_samples STATIC samples.cpp)
target_link_libraries(gpsatt_hal_samples PUBLIC gpsatt_hal)
target_include_directories(gpsatt_hal_samples PUBLIC ${PROJECT_SOURCE_DIR})

gpsatt_add_test(hal SOURCES
  test_crc16.cpp
  test_codec.cpp
  test_decoder.cpp
  test_sequence.cpp
  test_flight_links.cpp
  test_codec_refusals.cpp
  test_parse_refusals.cpp
  test_measurement_v2.cpp
  LIBS gpsatt_hal_samples gpsatt_hal_tm gpsatt_hal)

gpsatt_add_test(hal_host SOURCES test_host_link.cpp LIBS gpsatt_hal_host HOST_ONLY)

# gpsatt-tm's CSV writer, and the executable itself on random bytes.
if(GPSATT_HOST_PROGRAMS AND TARGET gpsatt_tm_lib)
  gpsatt_add_test(hal_tm SOURCES test_tm.cpp test_table_packets.cpp LIBS gpsatt_tm_lib gpsatt_hal_samples HOST_ONLY)
  add_test(NAME gpsatt_tm_random_bytes
    COMMAND sh -c "head -c 1000000 /dev/urandom > \"$1/random.bin\" && \"$0\" \"$1/random.bin\" --out \"$1/random_tm\" | tee \"$1/random_tm.txt\" && grep -q ' 0 packets accepted' \"$1/random_tm.txt\""
            $<TARGET_FILE:gpsatt-tm> ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(gpsatt_tm_random_bytes PROPERTIES LABELS "host")
endif()

# The non-volatile store and its CRC-32, the calibration table image and its
# segments (flight side: every target).
gpsatt_add_test(nv_store SOURCES test_nv_store.cpp test_nv_store_faults.cpp test_table.cpp test_status_names.cpp LIBS gpsatt_hal)
