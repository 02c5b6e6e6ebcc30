# Linux shim of the HAL (hal/include/hal) and the run-time CAN transport
# (SocketCAN or LCM), for the BCU and plant processes of the HIL harness.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET GLOBAL lcm)  # GLOBAL: hil/ generates its LCM types too
find_program(LCM_GEN lcm-gen REQUIRED)

# lcm-gen for the LCM types of a directory, generated as C at build time into
# a static library (abs_lcm_generate NAME DIR TYPE...). Each type is generated
# where it is owned: the bus frame here (hal/linux/lcm/can_frame_t.lcm, the LCM
# transport's wire type), the harness's telemetry in hil/lcm.
function(abs_lcm_generate lib dir)
  set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/lcmgen)
  set(gen_sources)
  foreach(type ${ARGN})
    add_custom_command(
      OUTPUT ${gen_dir}/abs_lcm_${type}.c ${gen_dir}/abs_lcm_${type}.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
      COMMAND ${LCM_GEN} -c --c-cpath ${gen_dir} --c-hpath ${gen_dir} ${dir}/${type}.lcm
      DEPENDS ${dir}/${type}.lcm
      COMMENT "lcm-gen ${type}.lcm"
      VERBATIM)
    list(APPEND gen_sources ${gen_dir}/abs_lcm_${type}.c)
  endforeach()
  add_library(${lib} STATIC ${gen_sources})
  target_include_directories(${lib} PUBLIC ${gen_dir})
  target_link_libraries(${lib} PUBLIC PkgConfig::LCM)
  set_target_properties(${lib} PROPERTIES C_STANDARD 99 POSITION_INDEPENDENT_CODE ON)
endfunction()
abs_lcm_generate(abs_lcm_can_types ${CMAKE_CURRENT_SOURCE_DIR}/lcm can_frame_t)

add_library(abs_hal_linux STATIC
  src/hal_linux.c
  src/transport_base.c
  src/can_transport.c
  src/socketcan.c
  src/lcm_transport.c
  src/slcan.c
  ${ABS_BCU_TASK_SOURCE}
)
target_include_directories(abs_hal_linux PUBLIC include)
target_link_libraries(abs_hal_linux PUBLIC abs_bcu_task_headers abs_hal_common abs_firmware abs_lcm_can_types PkgConfig::LCM)
target_compile_options(abs_hal_linux PRIVATE
  -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Werror)
