# Host tools: abs-sim (in-process closed loop), scoring, the comparison, HIL harness.
add_library(abs_hil STATIC
  src/bus_nodes.cpp
  src/scoring.cpp
  src/closed_loop.cpp
  src/trace.cpp
  src/faults.cpp
  src/rt_timing.cpp
  src/properties.cpp
  src/judged_run.cpp
)
target_include_directories(abs_hil PUBLIC include)
target_compile_options(abs_hil PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_link_libraries(abs_hil PUBLIC abs_plant abs_firmware)

add_executable(abs-sim src/abs_sim_main.cpp)
target_link_libraries(abs-sim PRIVATE abs_hil)

# Benchmark of one BCU period (docs/performance.md); not a test.
add_executable(abs-bench-bcu src/bench_bcu.cpp)
target_link_libraries(abs-bench-bcu PRIVATE abs_hil)
target_compile_definitions(abs-bench-bcu PRIVATE ABS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/hil/scenarios")

# HIL processes over a bus (docs/hil.md): abs-bcu, abs-plant and the harness abs-hil.
if(TARGET abs_hal_linux)
  add_subdirectory(bcu)
  add_subdirectory(plant)
  add_subdirectory(abs_hil)
endif()
