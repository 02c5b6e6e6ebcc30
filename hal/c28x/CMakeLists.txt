# F28335 shim (issue 6, docs/dsp.md).
set(ABS_C28X_SHIM_SOURCES
  c28x_sysctrl.c
  c28x_ecan.c
  c28x_shim.c
  ${ABS_BCU_TASK_SOURCE}
)

if(CMAKE_C_COMPILER_ID STREQUAL "TI")
  # Device build with cl2000 (c28x preset).
  enable_language(ASM)
  add_executable(abs_bcu_f28335 ${ABS_C28X_SHIM_SOURCES} c28x_main.c c28x_codestart.asm)
  set_target_properties(abs_bcu_f28335 PROPERTIES SUFFIX ".out")
  target_include_directories(abs_bcu_f28335 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(abs_bcu_f28335 PRIVATE "$<$<COMPILE_LANGUAGE:C>:${ABS_FIRMWARE_C_FLAGS}>")
  # The control core runs from RAM too: every firmware function into .TI.ramfunc.
  target_compile_options(abs_firmware PRIVATE --ramfunc=on)
  # ... except the boot-time initialisation (defaults, validation, derived
  # constants: abs_bcu_default_params, abs_bcu_init, abs_prot_default_params,
  # abs_prot_params_valid, abs_prot_init, abs_prot_reset, abs_tyre_init, the
  # built-in runways, abs_slipref_init, the laws' inits in laws_params.c), which runs before the timer starts
  # (and at a BCU restart) and stays in flash (docs/dsp.md, "Code and data
  # size").
  set_source_files_properties(${PROJECT_SOURCE_DIR}/firmware/src/bcu_params.c
                              ${PROJECT_SOURCE_DIR}/firmware/src/protections_params.c
                              ${PROJECT_SOURCE_DIR}/firmware/src/tyre_nominal_params.c
                              ${PROJECT_SOURCE_DIR}/firmware/src/slip_reference_params.c
                              ${PROJECT_SOURCE_DIR}/firmware/src/laws_params.c TARGET_DIRECTORY abs_firmware
                              PROPERTIES COMPILE_OPTIONS "--ramfunc=off")
  target_link_options(abs_bcu_f28335 PRIVATE
    --rom_model --reread_libs --warn_sections
    --stack_size=0x400 --heap_size=0
    --entry_point=code_start
    "--search_path=${C2000_CGT_ROOT}/lib"
    "--xml_link_info=abs_bcu_f28335_linkInfo.xml")
  # Linker command file, then the run-time library (libc.a selects
  # rts2800_fpu32.lib from the build options).
  target_link_libraries(abs_bcu_f28335 PRIVATE
    abs_bcu_task_headers abs_firmware
    ${CMAKE_CURRENT_SOURCE_DIR}/F28335.cmd
    "--library=libc.a")
  set_property(TARGET abs_bcu_f28335 APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/F28335.cmd)
elseif(ABS_TARGET_ARM_M4F)
  # Cortex-M4F: the same shim sources on the register model, so that the M4F
  # images run the F28335's period task c28x_bcu_period (stack bound and PIL,
  # docs/dsp.md). The model's access functions stand in for the device's
  # plain loads and stores.
  # Another target sees only the port (include/c28x/pil_port.h), never the shim's headers.
  add_library(abs_c28x_shim_m4f STATIC ${ABS_C28X_SHIM_SOURCES} regmodel/c28x_regmodel.c regmodel/c28x_pil_port.c)
  target_include_directories(abs_c28x_shim_m4f PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(abs_c28x_shim_m4f PUBLIC abs_bcu_task_headers abs_firmware)
  target_compile_options(abs_c28x_shim_m4f PRIVATE ${ABS_FIRMWARE_C_FLAGS})
elseif(NOT CMAKE_CROSSCOMPILING)
  # Host: the same shim sources against the register model (tests/dsp).
  # The tests see the shim's own headers, and the port as the PIL image uses it.
  add_library(abs_c28x_shim_host STATIC ${ABS_C28X_SHIM_SOURCES} regmodel/c28x_regmodel.c regmodel/c28x_pil_port.c)
  target_include_directories(abs_c28x_shim_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(abs_c28x_shim_host PUBLIC abs_bcu_task_headers abs_firmware)
  target_compile_options(abs_c28x_shim_host PRIVATE ${ABS_FIRMWARE_C_FLAGS})
endif()
