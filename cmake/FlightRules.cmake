# The flight compile rules, in one place.
#
# gpsatt_flight_code(<target>) marks a library as flight code: C++17, no
# exceptions, no RTTI, no thread-safe statics, every warning an error, a
# stack-usage file per object, and Eigen's heap guard on. The Eigen
# configuration itself (stack-object limit, assertion hook) lives in
# fsw/core/eigen.hpp, the one header through which flight code sees Eigen.

set(GPSATT_FLIGHT_CXX_FLAGS
  -fno-exceptions
  -fno-rtti
  -fno-threadsafe-statics
  -fno-asynchronous-unwind-tables
  -fstack-usage
  -Wall -Wextra -Werror
  -Wshadow
  -Wconversion
  -Wdouble-promotion
  -Wnon-virtual-dtor
  -Wold-style-cast
  -Wcast-align
  -Wnull-dereference
  -Wformat=2
)

# Every flight object file, whatever library it belongs to, is listed here so
# that the rule checks (symbol audit, stack report) see the whole flight code.
set_property(GLOBAL PROPERTY GPSATT_FLIGHT_TARGETS "")

function(gpsatt_flight_code target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:${GPSATT_FLIGHT_CXX_FLAGS}>)
  # EIGEN_NO_MALLOC turns any Eigen heap use in flight code into an assertion
  # (routed to the project's hook). It is private: tests may use dynamic
  # Eigen types for their independent checks.
  target_compile_definitions(${target} PRIVATE EIGEN_NO_MALLOC)
  target_link_libraries(${target} PUBLIC Eigen3::Eigen)
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
  set_property(GLOBAL APPEND PROPERTY GPSATT_FLIGHT_TARGETS ${target})
endfunction()

# Host-side code (simulator, tools, host drivers): ordinary C++17 with warnings on.
function(gpsatt_host_code target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror -Wshadow)
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()
