# gpsatt: GPS carrier-phase attitude determination with on-board multipath calibration.
cmake_minimum_required(VERSION 3.25)
project(gpsatt VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)

# Host programs (simulator, tools, host drivers) are built only for the host;
# a cross build carries the flight code and its unit tests alone.
if(CMAKE_CROSSCOMPILING)
  set(GPSATT_HOST_DEFAULT OFF)
else()
  set(GPSATT_HOST_DEFAULT ON)
endif()
option(GPSATT_HOST_PROGRAMS "Build the simulator, host drivers and tools" ${GPSATT_HOST_DEFAULT})
option(GPSATT_TESTS "Build the CppUTest suites" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(FlightRules)
# A cross toolchain file may name its target's module (start-up code, linker
# script, target CppUTest, the gpsatt_target_* hooks): cmake/Target*.cmake.
if(GPSATT_TARGET_MODULE)
  include(${GPSATT_TARGET_MODULE})
endif()
if(GPSATT_TESTS)
  include(CppUTest)
  enable_testing()
endif()

add_subdirectory(fsw)
add_subdirectory(hal)
if(GPSATT_HOST_PROGRAMS)
  add_subdirectory(sim)
  add_subdirectory(tools)
endif()
if(GPSATT_TESTS)
  add_subdirectory(tests)
endif()
