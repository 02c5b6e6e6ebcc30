# abs-plant: the plant on its own loop, playing the RDU / EMAC / cockpit nodes (docs/hil.md).
add_executable(abs-plant abs_plant_main.cpp)
target_link_libraries(abs-plant PRIVATE abs_hil abs_hal_linux)
target_compile_options(abs-plant PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
