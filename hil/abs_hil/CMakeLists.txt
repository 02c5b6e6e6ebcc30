# abs-hil: the harness that runs abs-bcu and abs-plant (docs/hil.md).
add_executable(abs-hil abs_hil_main.cpp)
target_compile_options(abs-hil PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_compile_definitions(abs-hil PRIVATE
  ABS_BCU_PATH="$<TARGET_FILE:abs-bcu>"
  ABS_PLANT_PATH="$<TARGET_FILE:abs-plant>"
  ABS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ABS_PYTHON="${ABS_PYTHON}")
add_dependencies(abs-hil abs-bcu abs-plant)
