# BCU firmware: pure C99 control core. No HAL headers, no heap, no globals.
add_library(abs_firmware STATIC
  src/tyre_nominal.c
  src/tyre_nominal_params.c
  src/slip_blf.c
  src/slip_reference.c
  src/slip_reference_params.c
  src/pressure_csmc.c
  src/comparison_laws.c
  src/etm.c
  src/can_frame.c
  src/e2e.c
  src/messages.c
  src/protections.c
  src/protections_params.c
  src/bcu_params.c
  src/laws_params.c
  src/bcu_rx.c
  src/bcu_protect.c
  src/bcu_law.c
  src/bcu_channel.c
  src/bcu.c
)
target_include_directories(abs_firmware PUBLIC include)
target_compile_options(abs_firmware PRIVATE ${ABS_FIRMWARE_C_FLAGS})
# <math.h> float functions only (sqrtf, expf, atanf, sinf, fabsf).
find_library(ABS_LIBM m)
if(ABS_LIBM)
  target_link_libraries(abs_firmware PUBLIC ${ABS_LIBM})
endif()
