# abs-plant: the plant on its own loop, playing the RDU / EMAC / cockpit nodes (docs/hil.md).
# plant_process.cpp is the run (abs_hil::run_closed_loop with a bus link); abs_plant_main.cpp its command line.
add_executable(abs-plant abs_plant_main.cpp plant_process.cpp)
target_link_libraries(abs-plant PRIVATE abs_hil_core abs_hal_linux abs_lcm_types CLI11::CLI11)
target_compile_options(abs-plant PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
