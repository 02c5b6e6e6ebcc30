# Host tools: abs-sim (in-process closed loop), scoring, the comparison, HIL harness.

# BCU parameter files (docs/bcu-params.md): what a BCU is flashed with, and the
# bcu_restart schedule of its test hooks. Neither the scenario nor the plant:
# the BCU processes link this and nothing of the rig (the configure-time check
# in hil/bcu/CMakeLists.txt, tests/hil/check_bcu_no_plant.sh).
find_package(tomlplusplus 3 REQUIRED)
add_library(abs_bcu_config STATIC
  src/bcu_config.cpp
  src/controller_keys.cpp
  src/bcu_restarts.cpp
  src/toml_reader.cpp
)
target_include_directories(abs_bcu_config PUBLIC include)
target_compile_options(abs_bcu_config PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_link_libraries(abs_bcu_config PUBLIC abs_firmware PRIVATE tomlplusplus::tomlplusplus)
target_compile_definitions(abs_bcu_config PRIVATE
  ABS_BCU_REFERENCE_PARAMS="${CMAKE_CURRENT_SOURCE_DIR}/bcu/params/reference.toml")

# Scenario files (docs/scenarios.md): the plant's configuration (abs_plant_config,
# never the plant) and the rig's view of the BCU (its parameter file, the
# overrides, what the aircraft tells it).
add_library(abs_scenario STATIC
  src/scenario.cpp
  src/bcu_params.cpp
)
target_include_directories(abs_scenario PUBLIC include)
target_compile_options(abs_scenario PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_link_libraries(abs_scenario PUBLIC abs_bcu_config abs_plant_config abs_firmware
                      PRIVATE tomlplusplus::tomlplusplus)

# The one JSON writer of the harness's files (abs_hil/json.hpp; Debian
# nlohmann-json3-dev, header-only): the record, the properties, timing.json, floor.json.
find_package(nlohmann_json 3 REQUIRED)
add_library(abs_json STATIC src/json.cpp)
target_include_directories(abs_json PUBLIC include)
target_compile_options(abs_json PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_link_libraries(abs_json PUBLIC nlohmann_json::nlohmann_json)

# The timing verdicts of a real-time run (abs_hil/rt_timing.hpp: the host's, judged from what
# abs-plant measured; abs_hil/bcu_own_timing.hpp: the BCU's own, measured inside abs-bcu).
# JSON only, no plant: abs-bcu links it.
add_library(abs_rt_timing STATIC src/rt_timing.cpp src/bcu_own_timing.cpp)
target_include_directories(abs_rt_timing PUBLIC include)
target_compile_options(abs_rt_timing PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_link_libraries(abs_rt_timing PUBLIC abs_json)

# The closed loop and what judges it, whatever carries the BCU (abs-plant links this).
add_library(abs_hil_core STATIC
  src/bus_nodes.cpp
  src/scoring.cpp
  src/closed_loop.cpp
  src/trace.cpp
  src/faults.cpp
  src/properties.cpp
)
target_include_directories(abs_hil_core PUBLIC include)
target_compile_options(abs_hil_core PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_link_libraries(abs_hil_core PUBLIC abs_scenario abs_plant abs_firmware abs_bcu_task_headers abs_json abs_rt_timing)

# ... and the in-process run: the BCU task on the loop HAL (abs-sim, the tests).
add_library(abs_hil STATIC src/inprocess.cpp src/judged_run.cpp)
target_compile_options(abs_hil PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_link_libraries(abs_hil PUBLIC abs_hil_core abs_loop_hal)

add_executable(abs-sim src/abs_sim_main.cpp)
target_link_libraries(abs-sim PRIVATE abs_hil)

# Benchmark of one BCU period (docs/performance.md); not a test.
add_executable(abs-bench-bcu src/bench_bcu.cpp)
target_link_libraries(abs-bench-bcu PRIVATE abs_hil)
target_compile_definitions(abs-bench-bcu PRIVATE ABS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/hil/scenarios")

# HIL processes over a bus (docs/hil.md): abs-bcu, abs-plant and the harness abs-hil.
# The two process mains parse their command lines with CLI11 (Debian libcli11-dev, header-only).
if(TARGET abs_hal_linux)
  find_package(CLI11 2 REQUIRED)
  # The harness's LCM telemetry types (hil/lcm: bcu_telemetry_t, plant_state_t),
  # generated here where they are owned (abs_lcm_generate: hal/linux/CMakeLists.txt;
  # the bus frame type can_frame_t is the LCM transport's, in hal/linux/lcm).
  abs_lcm_generate(abs_lcm_types ${CMAKE_CURRENT_SOURCE_DIR}/lcm bcu_telemetry_t plant_state_t)
  add_subdirectory(bcu)
  add_subdirectory(plant)
  add_subdirectory(abs_hil)
endif()
