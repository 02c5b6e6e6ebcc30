# HAL: one header set (include/hal), one implementation directory per target,
# chosen at link time (docs/hal.md).
add_library(abs_hal_headers INTERFACE)
target_include_directories(abs_hal_headers INTERFACE include)
target_link_libraries(abs_hal_headers INTERFACE abs_firmware)

# F28335 shim: the device image with cl2000, the register-model library on the host.
add_subdirectory(c28x)

# Cortex-M4F bare-metal image (arm-m4f preset, cmake/toolchains/arm-none-eabi.cmake).
if(ABS_TARGET_ARM_M4F)
  add_subdirectory(arm_m4f)
endif()

# Linux shim + run-time CAN transport (SocketCAN / LCM) for the HIL processes.
if(ABS_BUILD_HOST AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_subdirectory(linux)
endif()
