# aarch64 Linux: Debian's g++-aarch64-linux-gnu, tests run under
# qemu-aarch64 (user mode) with the cross C library as its root. CppUTest is
# Debian's libcpputest-dev:arm64 (multiarch), found through pkg-config.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(GPSATT_TARGET aarch64-linux)

set(GPSATT_CROSS_PREFIX aarch64-linux-gnu-)
set(CMAKE_C_COMPILER ${GPSATT_CROSS_PREFIX}gcc)
set(CMAKE_CXX_COMPILER ${GPSATT_CROSS_PREFIX}g++)
foreach(tool ar ranlib nm objcopy objdump strip size readelf)
  string(TOUPPER ${tool} var)
  find_program(CMAKE_${var} ${GPSATT_CROSS_PREFIX}${tool})
endforeach()

# pkg-config sees only the arm64 multiarch .pc files (cmake/CppUTest.cmake).
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")
# Eigen is header-only: the host's package config serves every target.
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen's CMake package")

set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L /usr/aarch64-linux-gnu)
