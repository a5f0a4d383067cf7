# Cortex-M7 bare metal: arm-none-eabi GCC, hard float (FPv5 double
# precision), newlib-nano, Arm semihosting, run under QEMU's mps2-an500.
# Start-up code, linker script and the test/flight image set-up live in
# cmake/TargetCortexM7.cmake and cmake/cortex-m7/ (docs/build.md).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(GPSATT_TARGET cortex-m7)
set(GPSATT_TARGET_MODULE ${CMAKE_CURRENT_LIST_DIR}/TargetCortexM7.cmake)

set(GPSATT_CROSS_PREFIX arm-none-eabi-)
set(CMAKE_C_COMPILER ${GPSATT_CROSS_PREFIX}gcc)
set(CMAKE_CXX_COMPILER ${GPSATT_CROSS_PREFIX}g++)
set(CMAKE_ASM_COMPILER ${GPSATT_CROSS_PREFIX}gcc)
foreach(tool ar ranlib nm objcopy objdump strip size readelf)
  string(TOUPPER ${tool} var)
  find_program(CMAKE_${var} ${GPSATT_CROSS_PREFIX}${tool})
endforeach()
set(GPSATT_SIZE ${CMAKE_SIZE})

set(GPSATT_CPU_FLAGS "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard")
set(CMAKE_C_FLAGS_INIT "${GPSATT_CPU_FLAGS} -ffunction-sections -fdata-sections")
# -Wno-psabi: GCC's note that GCC 7.1 changed how some Eigen arguments are
# passed (one ABI for the whole image; nothing links older objects).
set(CMAKE_CXX_FLAGS_INIT "${GPSATT_CPU_FLAGS} -ffunction-sections -fdata-sections -Wno-psabi")
set(CMAKE_ASM_FLAGS_INIT "${GPSATT_CPU_FLAGS}")
# newlib-nano; the project's own start-up code replaces crt0 (hence
# -nostartfiles); the semihosting syscalls (librdimon_nano), the linker script
# and the start-up object are added per executable by TargetCortexM7.cmake.
set(CMAKE_EXE_LINKER_FLAGS_INIT "${GPSATT_CPU_FLAGS} --specs=nano.specs -nostartfiles -Wl,--gc-sections")

# Nothing links without the start-up code: compiler checks build a library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)

# CTest runs every target executable under QEMU through this wrapper (exit
# code of the program, output on stdout, killed after GPSATT_QEMU_TIMEOUT s).
set(CMAKE_CROSSCOMPILING_EMULATOR ${CMAKE_CURRENT_LIST_DIR}/cortex-m7/run-qemu.sh)
