# abs-bcu: firmware + Linux shim (docs/hil.md).
add_executable(abs-bcu abs_bcu_main.cpp)
target_link_libraries(abs-bcu PRIVATE abs_hil abs_hal_linux)
target_compile_options(abs-bcu PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
