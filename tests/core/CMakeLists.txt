gpsatt_add_test(core SOURCES
  test_static_vector.cpp
  test_ring_buffer.cpp
  test_constants.cpp
  test_assert.cpp
  test_types.cpp
  test_finite.cpp)
