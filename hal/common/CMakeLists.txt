# Code every target may use (docs/hal.md "hal/common"): the harness-only frames
# HIL_TICK / HIL_ACK and the PIL parameter frames (hil_frames.c) and the SLCAN
# line codec (slcan_codec.c). C99 with the firmware's warnings, on the firmware
# library only; linked by the Linux transport and processes, the Cortex-M4F
# PIL image and abs-replay-bcu. Not part of the F28335 image.
add_library(abs_hal_common STATIC hil_frames.c slcan_codec.c)
target_include_directories(abs_hal_common PUBLIC include)
target_link_libraries(abs_hal_common PUBLIC abs_firmware)
target_compile_options(abs_hal_common PRIVATE ${ABS_FIRMWARE_C_FLAGS})
set_target_properties(abs_hal_common PROPERTIES C_STANDARD 99 POSITION_INDEPENDENT_CODE ON)
