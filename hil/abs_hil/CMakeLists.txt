# abs-hil: the harness that runs abs-bcu and abs-plant (docs/hil.md).
add_executable(abs-hil abs_hil_main.cpp host_rt.cpp)
find_package(Threads REQUIRED)
target_link_libraries(abs-hil PRIVATE Threads::Threads abs_json abs_rt_timing)
target_compile_options(abs-hil PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_compile_definitions(abs-hil PRIVATE
  ABS_BCU_PATH="$<TARGET_FILE:abs-bcu>"
  ABS_PLANT_PATH="$<TARGET_FILE:abs-plant>"
  ABS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ABS_PYTHON="${ABS_PYTHON}")
add_dependencies(abs-hil abs-bcu abs-plant)

# The platform's real-time floor, placed like a real-time run (docs/performance.md).
add_executable(abs-wake-probe wake_probe_main.cpp host_rt.cpp)
target_compile_options(abs-wake-probe PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_link_libraries(abs-wake-probe PRIVATE Threads::Threads abs_json)
