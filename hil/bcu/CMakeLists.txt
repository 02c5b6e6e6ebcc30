# The BCU processes link the firmware, the Linux shim and the scenario reader
# (abs_scenario: the parameter set and the bcu_restart schedule), never the
# plant: a BCU must not see the truth (tests/hil/check_bcu_no_plant.sh).
# abs-bcu: firmware + Linux shim (docs/hil.md).
add_executable(abs-bcu abs_bcu_main.cpp)
target_link_libraries(abs-bcu PRIVATE abs_scenario abs_hal_linux abs_lcm_types abs_rt_timing CLI11::CLI11)
target_compile_options(abs-bcu PRIVATE -Wall -Wextra -Wpedantic -Wshadow)

# abs-replay-bcu: the firmware stepped by recorded frames on stdin (abs-replay, docs/hil.md).
add_executable(abs-replay-bcu abs_replay_bcu.cpp)
target_link_libraries(abs-replay-bcu PRIVATE abs_scenario abs_hal_linux)
target_compile_options(abs-replay-bcu PRIVATE -Wall -Wextra -Wpedantic -Wshadow)

# At configure time too: no path from a BCU process's link libraries to abs_plant.
function(abs_check_no_plant target)
  set(todo ${ARGN})
  set(seen "")
  while(todo)
    list(POP_FRONT todo lib)
    if(lib IN_LIST seen OR NOT TARGET ${lib})
      continue()
    endif()
    list(APPEND seen ${lib})
    if(lib STREQUAL "abs_plant")
      message(FATAL_ERROR "${target} links abs_plant (through ${seen}): a BCU process must not link the plant")
    endif()
    get_target_property(deps ${lib} INTERFACE_LINK_LIBRARIES)
    if(deps)
      list(APPEND todo ${deps})
    endif()
  endwhile()
endfunction()
foreach(t abs-bcu abs-replay-bcu)
  get_target_property(_libs ${t} LINK_LIBRARIES)
  abs_check_no_plant(${t} ${_libs})
endforeach()
