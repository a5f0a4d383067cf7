# Host tools: the telemetry decoder (tools/tm, gpsatt-tm) and the evaluation
# (tools/eval, gpsatt-eval), RINEX to packets (tools/rinex, gpsatt-rinex).
foreach(dir tm eval rinex)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
