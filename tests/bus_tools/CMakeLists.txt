# python-can interface abs-lcm and abs-replay (label bus_tools; docs/hil.md
# "python-can" and "abs-replay"). Lockstep runs only, each in a private network
# namespace of its own (parallel-safe); a few seconds each.
if(TARGET abs-hil AND TARGET abs-replay-bcu)
  foreach(case fingerprint recorder_plant_side lockstep_logs player_into_bcu replay_exact replay_changed_gain replay_bad_input)
    add_test(NAME bus_tools.${case}
             COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bus_tools_tests.py ${case}
                     --build ${CMAKE_BINARY_DIR} --src ${PROJECT_SOURCE_DIR})
    # 77: no private network namespace (the skip gate of CI fails on it: it lists no condition for it)
    set_tests_properties(bus_tools.${case} PROPERTIES LABELS bus_tools TIMEOUT 120 SKIP_RETURN_CODE 77)
  endforeach()
endif()
