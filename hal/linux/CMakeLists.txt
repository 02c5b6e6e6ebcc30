# Linux shim of the HAL (hal/include/hal) and the run-time CAN transport
# (SocketCAN or LCM), for the BCU and plant processes of the HIL harness.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_program(LCM_GEN lcm-gen REQUIRED)

# LCM types (hil/lcm/*.lcm), generated as C at build time.
set(ABS_LCM_DIR ${PROJECT_SOURCE_DIR}/hil/lcm)
set(ABS_LCM_TYPES can_frame_t bcu_telemetry_t plant_state_t)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/lcmgen)
set(gen_sources)
foreach(type ${ABS_LCM_TYPES})
  add_custom_command(
    OUTPUT ${gen_dir}/abs_lcm_${type}.c ${gen_dir}/abs_lcm_${type}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
    COMMAND ${LCM_GEN} -c --c-cpath ${gen_dir} --c-hpath ${gen_dir} ${ABS_LCM_DIR}/${type}.lcm
    DEPENDS ${ABS_LCM_DIR}/${type}.lcm
    COMMENT "lcm-gen ${type}.lcm"
    VERBATIM)
  list(APPEND gen_sources ${gen_dir}/abs_lcm_${type}.c)
endforeach()
add_library(abs_lcm_types STATIC ${gen_sources})
target_include_directories(abs_lcm_types PUBLIC ${gen_dir})
target_link_libraries(abs_lcm_types PUBLIC PkgConfig::LCM)
set_target_properties(abs_lcm_types PROPERTIES C_STANDARD 99 POSITION_INDEPENDENT_CODE ON)

add_library(abs_hal_linux STATIC
  src/hal_linux.c
  src/transport_base.c
  src/can_transport.c
  src/socketcan.c
  src/lcm_transport.c
  src/slcan.c
  src/hil_frames.c
  ${ABS_BCU_TASK_SOURCE}
)
target_include_directories(abs_hal_linux PUBLIC include)
target_link_libraries(abs_hal_linux PUBLIC abs_hal_headers abs_firmware abs_lcm_types PkgConfig::LCM)
target_compile_options(abs_hal_linux PRIVATE
  -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Werror)
