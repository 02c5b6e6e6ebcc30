# Cortex-M4F bare-metal image: the firmware, a startup file, and a main that
# runs a closed-loop self-test against a tiny embedded plant, through the BCU
# task (hal/app/bcu_task.c) on an in-memory bus (m4f_loop_hal.c), and reports
# over semihosting (QEMU mps2-an386, docs/dsp.md).
add_executable(abs_bcu_m4f m4f_startup.c m4f_semihost.c m4f_selftest.c m4f_main.c m4f_loop_hal.c
               ${ABS_BCU_TASK_SOURCE})
set_target_properties(abs_bcu_m4f PROPERTIES SUFFIX ".elf")
target_link_libraries(abs_bcu_m4f PRIVATE abs_bcu_task_headers abs_firmware)
target_compile_options(abs_bcu_m4f PRIVATE ${ABS_FIRMWARE_C_FLAGS})
target_link_options(abs_bcu_m4f PRIVATE
  -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld
  -Wl,-Map=$<TARGET_FILE_DIR:abs_bcu_m4f>/abs_bcu_m4f.map
  -Wl,--cref)
set_property(TARGET abs_bcu_m4f APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
add_custom_command(TARGET abs_bcu_m4f POST_BUILD
  COMMAND ${CMAKE_SIZE} $<TARGET_FILE:abs_bcu_m4f>
  VERBATIM)

# Processor-in-the-loop image: the F28335 period task (hal/c28x on the
# register model) stepped per HIL_TICK received over UART0 as SLCAN text
# (docs/dsp.md "Processor in the loop"). Its objects are also what the stack
# bound (tests/dsp/stack_bound.py) analyses from the period entry.
add_executable(abs_bcu_m4f_pil m4f_startup.c m4f_semihost.c m4f_uart.c m4f_pil_main.c)
set_target_properties(abs_bcu_m4f_pil PROPERTIES SUFFIX ".elf")
target_link_libraries(abs_bcu_m4f_pil PRIVATE abs_c28x_shim_m4f abs_hal_common abs_firmware)
target_compile_options(abs_bcu_m4f_pil PRIVATE ${ABS_FIRMWARE_C_FLAGS})
target_link_options(abs_bcu_m4f_pil PRIVATE
  -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld
  -Wl,-Map=$<TARGET_FILE_DIR:abs_bcu_m4f_pil>/abs_bcu_m4f_pil.map)
set_property(TARGET abs_bcu_m4f_pil APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
