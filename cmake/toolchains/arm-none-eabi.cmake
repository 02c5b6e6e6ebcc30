# Cortex-M4F bare metal with GNU Arm Embedded (Debian gcc-arm-none-eabi +
# libnewlib-arm-none-eabi): the arm-m4f preset. The M4F's FPv4-SP is, like the
# C28x FPU32, a single-precision-only FPU, so this build is where the firmware
# proves it needs no double-precision arithmetic (docs/dsp.md).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m4)

set(ABS_ARM_TRIPLE arm-none-eabi)
find_program(ABS_ARM_GCC ${ABS_ARM_TRIPLE}-gcc)
if(NOT ABS_ARM_GCC)
  message(FATAL_ERROR "arm-none-eabi.cmake: ${ABS_ARM_TRIPLE}-gcc not found "
                      "(apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi)")
endif()
get_filename_component(ABS_ARM_BIN "${ABS_ARM_GCC}" DIRECTORY)
set(CMAKE_C_COMPILER   "${ABS_ARM_BIN}/${ABS_ARM_TRIPLE}-gcc")
set(CMAKE_CXX_COMPILER "${ABS_ARM_BIN}/${ABS_ARM_TRIPLE}-g++")
set(CMAKE_ASM_COMPILER "${ABS_ARM_BIN}/${ABS_ARM_TRIPLE}-gcc")
set(CMAKE_SIZE    "${ABS_ARM_BIN}/${ABS_ARM_TRIPLE}-size"    CACHE FILEPATH "")
set(CMAKE_NM_ARM  "${ABS_ARM_BIN}/${ABS_ARM_TRIPLE}-nm"      CACHE FILEPATH "")
set(CMAKE_OBJCOPY "${ABS_ARM_BIN}/${ABS_ARM_TRIPLE}-objcopy" CACHE FILEPATH "")

set(ABS_M4F_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
# -fno-short-enums: enums of int size, as on the x86-64 host (and, in its own
# 16-bit int, on the C28x), so that abs_bcu_params_t has the host's layout and
# the processor-in-the-loop image can take the plant's parameter set byte for
# byte (checked by abs_pil_params_layout, docs/dsp.md). arm-none-eabi's default
# is variable-size enums, and newlib is built so: ld warns per libm object.
# No enum crosses the firmware/newlib interface (float functions and
# memcpy/memset only), so --no-enum-size-warning silences a harmless warning.
# Applied, with -fcallgraph-info=su (stack bound), by hal/CMakeLists.txt to
# every target of the build: options there reach build trees configured before
# they existed, where CMAKE_C_FLAGS_INIT would not.
set(ABS_M4F_ENUM_FLAGS "-fno-short-enums")
set(CMAKE_C_FLAGS_INIT   "${ABS_M4F_CPU_FLAGS} -ffunction-sections -fdata-sections -fstack-usage")
set(CMAKE_CXX_FLAGS_INIT "${ABS_M4F_CPU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_ASM_FLAGS_INIT "${ABS_M4F_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT
    "${ABS_M4F_CPU_FLAGS} -nostartfiles -Wl,--gc-sections --specs=nano.specs --specs=nosys.specs")

# No executable can be linked without our startup code and linker script.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)

# libm by name, so that the driver picks the thumb/v7e-m+fp/hard multilib
# (a full path found by find_library would be the wrong multilib).
set(ABS_LIBM m CACHE STRING "math library of the arm-m4f build")
set(ABS_TARGET_ARM_M4F ON)
