# abs-bcu: firmware + Linux shim (docs/hil.md).
add_executable(abs-bcu abs_bcu_main.cpp)
target_link_libraries(abs-bcu PRIVATE abs_hil abs_hal_linux)
target_compile_options(abs-bcu PRIVATE -Wall -Wextra -Wpedantic -Wshadow)

# abs-replay-bcu: the firmware stepped by recorded frames on stdin (abs-replay, docs/hil.md).
add_executable(abs-replay-bcu abs_replay_bcu.cpp)
target_link_libraries(abs-replay-bcu PRIVATE abs_hil abs_hal_linux)
target_compile_options(abs-replay-bcu PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
