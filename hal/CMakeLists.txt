# HAL: one header set (include/hal), one implementation directory per target,
# chosen at link time (docs/hal.md).
add_library(abs_hal_headers INTERFACE)
target_include_directories(abs_hal_headers INTERFACE include)
target_link_libraries(abs_hal_headers INTERFACE abs_firmware)

# Cortex-M4F: int-sized enums (the host's layout of abs_bcu_params_t, for the
# PIL parameter hand-over) and GCC's call graph for the stack bound, on the
# firmware library and on every target below (cmake/toolchains/arm-none-eabi.cmake).
if(ABS_TARGET_ARM_M4F)
  target_compile_options(abs_firmware PRIVATE ${ABS_M4F_ENUM_FLAGS} -fcallgraph-info=su)
  add_compile_options(${ABS_M4F_ENUM_FLAGS} -fcallgraph-info=su)
  add_link_options(-Wl,--no-enum-size-warning)
endif()

# The BCU period task of every target (hal/app/bcu_task.c, docs/hal.md): C99 on
# the HAL headers and the firmware, compiled into each target's image next to
# that target's HAL implementation. Its header is the application's
# (hal/app/include/app/bcu_task.h), not one of the HAL's: abs_bcu_task_headers.
set(ABS_BCU_TASK_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/app/bcu_task.c)
add_library(abs_bcu_task_headers INTERFACE)
target_include_directories(abs_bcu_task_headers INTERFACE app/include)
target_link_libraries(abs_bcu_task_headers INTERFACE abs_hal_headers)

# Code every target but the F28335 image uses (the harness frames, the SLCAN codec).
if(ABS_BUILD_HOST OR ABS_TARGET_ARM_M4F)
  add_subdirectory(common)
endif()

# F28335 shim: the device image with cl2000, the register-model library on the host.
add_subdirectory(c28x)

# Cortex-M4F bare-metal image (arm-m4f preset, cmake/toolchains/arm-none-eabi.cmake).
if(ABS_TARGET_ARM_M4F)
  add_subdirectory(arm_m4f)
endif()

# The loop HAL (hal/loop, docs/hal.md "The loop HAL"): the HAL as an in-memory
# bus, with the BCU task, for the harness's in-process run (abs-sim, the tests),
# abs-replay-bcu and the BCU benchmark.
if(ABS_BUILD_HOST)
  add_library(abs_loop_hal STATIC loop/loop_hal.c ${ABS_BCU_TASK_SOURCE})
  target_include_directories(abs_loop_hal PUBLIC loop)
  target_link_libraries(abs_loop_hal PUBLIC abs_bcu_task_headers abs_firmware)
  target_compile_options(abs_loop_hal PRIVATE
    -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Werror)
endif()

# Linux shim + run-time CAN transport (SocketCAN / LCM) for the HIL processes.
if(ABS_BUILD_HOST AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_subdirectory(linux)
endif()
