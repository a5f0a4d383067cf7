# CppUTest as an imported target, gpsatt::cpputest.
#
# Debian's CppUTest CMake package config is broken, so the host and aarch64
# builds find it through pkg-config (the toolchain file points pkg-config at
# the target's multiarch directory). The bare-metal build uses a CppUTest
# built from Debian's source package into the build tree: the toolchain file
# sets GPSATT_CPPUTEST_PREFIX to it.
if(TARGET gpsatt::cpputest)
  return()
endif()

add_library(gpsatt::cpputest INTERFACE IMPORTED)
if(GPSATT_CPPUTEST_PREFIX)
  find_library(GPSATT_CPPUTEST_LIB CppUTest PATHS ${GPSATT_CPPUTEST_PREFIX}/lib NO_DEFAULT_PATH REQUIRED)
  find_library(GPSATT_CPPUTESTEXT_LIB CppUTestExt PATHS ${GPSATT_CPPUTEST_PREFIX}/lib NO_DEFAULT_PATH REQUIRED)
  target_include_directories(gpsatt::cpputest INTERFACE ${GPSATT_CPPUTEST_PREFIX}/include)
  target_link_libraries(gpsatt::cpputest INTERFACE ${GPSATT_CPPUTESTEXT_LIB} ${GPSATT_CPPUTEST_LIB})
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CPPUTEST REQUIRED IMPORTED_TARGET cpputest>=4.0)
  target_link_libraries(gpsatt::cpputest INTERFACE PkgConfig::CPPUTEST)
endif()
