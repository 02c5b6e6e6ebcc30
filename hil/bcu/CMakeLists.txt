# The BCU processes link the firmware, the Linux shim and the BCU parameter
# file's reader (abs_bcu_config: the parameter set and the restart hooks), never
# the scenario loader or the plant: a BCU is told what is flashed, not the
# world (tests/hil/check_bcu_no_plant.sh, and the check below).
# abs-bcu: firmware + Linux shim (docs/hil.md).
add_executable(abs-bcu abs_bcu_main.cpp)
target_link_libraries(abs-bcu PRIVATE abs_bcu_config abs_hal_linux abs_lcm_types abs_rt_timing CLI11::CLI11)
target_compile_options(abs-bcu PRIVATE -Wall -Wextra -Wpedantic -Wshadow)

# abs-replay-bcu: the BCU task on the loop HAL, stepped by recorded frames on stdin
# (abs-replay, docs/hil.md).
add_executable(abs-replay-bcu abs_replay_bcu.cpp)
target_link_libraries(abs-replay-bcu PRIVATE abs_bcu_config abs_loop_hal abs_hal_common)
target_compile_options(abs-replay-bcu PRIVATE -Wall -Wextra -Wpedantic -Wshadow)

# At configure time too: no path from a BCU process's link libraries to the
# plant, its configuration types or the scenario loader.
function(abs_check_no_plant target)
  set(todo ${ARGN})
  set(seen "")
  while(todo)
    list(POP_FRONT todo lib)
    if(lib IN_LIST seen OR NOT TARGET ${lib})
      continue()
    endif()
    list(APPEND seen ${lib})
    if(lib MATCHES "^(abs_plant|abs_plant_config|abs_scenario)$")
      message(FATAL_ERROR "${target} links ${lib} (through ${seen}): a BCU process must not link the plant, "
                          "its configuration or the scenario loader")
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
