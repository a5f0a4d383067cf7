# The app unit: the flight module and the flight image's entry point.
#
# Flight module sources go into the flight library like every unit's:
#   target_sources(gpsatt_fsw PRIVATE flight_module.cpp ...)
# (add the line once the file exists).
#
# The cortex-m7 flight image, gpsatt_flight_image, is built only in the
# cortex-m7 preset (the target module defines gpsatt_target_flight_image):
# target_main.cpp, compiled as flight code in gpsatt_app_image, linked with
# gpsatt_fsw, the start-up code and the linker script, without CppUTest. Its
# size is the footprint check's subject (tests/rules/check_footprint.py).
# Whatever main() references is in the image (the link drops unreferenced
# sections), so the footprint grows as main() constructs and steps more of
# the flight module; an image-only source file goes into gpsatt_app_image.
if(COMMAND gpsatt_target_flight_image)
  add_library(gpsatt_app_image STATIC target_main.cpp)
  gpsatt_flight_code(gpsatt_app_image)
  target_link_libraries(gpsatt_app_image PUBLIC gpsatt_fsw)

  add_executable(gpsatt_flight_image)
  target_link_libraries(gpsatt_flight_image PRIVATE gpsatt_app_image)
  gpsatt_target_flight_image(gpsatt_flight_image)
endif()
