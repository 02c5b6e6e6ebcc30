# HIL harness tests (label hil): the processes over LCM in private network
# namespaces (parallel-safe), SocketCAN's error path on a kernel without CAN.
if(TARGET abs-hil)
  foreach(case lockstep_matches_sim realtime_dry realtime_busy_core realtime_free_running killed_bcu killed_plant interrupt missing_route socketcan_unavailable
               lockstep_fault_sensor_noise lockstep_fault_frame_loss_random lockstep_fault_bcu_restart
               lockstep_pilot_release_fb_lost lockstep_surprise_dry_told_wet lockstep_hazard_gap_10ms_wet
               lockstep_pilot_step_wet lockstep_bcu_overruns timing_rule bcu_slow bcu_drops_answers)
    add_test(NAME hil.${case}
             COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/hil_tests.py ${case}
                     --build ${CMAKE_BINARY_DIR} --src ${PROJECT_SOURCE_DIR})
    set_tests_properties(hil.${case} PROPERTIES LABELS hil TIMEOUT 120)
  endforeach()
  # real time measures timing: alone on the machine, not beside a compile job;
  # realtime_busy_core brings its own one-core load (a shell loop)
  set_tests_properties(hil.realtime_dry hil.realtime_busy_core hil.realtime_free_running PROPERTIES RUN_SERIAL ON TIMEOUT 200)
  # the end-to-end timing cannot be judged on a host whose own wake-up probe missed periods: skipped
  # (allowed by tests/skip_allowlist.txt under host-could-not-keep-time), never passed
  set_tests_properties(hil.realtime_dry hil.realtime_busy_core hil.realtime_free_running PROPERTIES SKIP_RETURN_CODE 77)
  # a BCU with a test hook must fail its own figures, idle and beside a busy core (two short runs each):
  # alone on the machine, like the other real-time runs
  set_tests_properties(hil.bcu_slow hil.bcu_drops_answers PROPERTIES RUN_SERIAL ON)
  if(ABS_SANITIZE)
    # under the sanitizers the real-time runs are judged on what instrumentation does not change
    # (no sanitizer report, the record, the stop); their timing is the host tree's to judge
    set_tests_properties(hil.realtime_dry hil.realtime_free_running PROPERTIES ENVIRONMENT ABS_INSTRUMENTED=1)
  endif()
  # on a kernel with CAN the error path cannot be shown: skipped, not passed
  set_tests_properties(hil.socketcan_unavailable PROPERTIES SKIP_RETURN_CODE 77)
endif()

# In-process (label unit): the SLCAN transport against a Unix socket the test
# serves, and the free-running timing verdict.
if(TARGET abs_hal_linux AND TARGET abs_hil)
  abs_add_gtest(test_slcan_free_running LABEL unit SOURCES test_slcan_free_running.cpp LIBS abs_hil_core abs_hal_linux)
endif()

# The timing judges limit by limit: the host's verdict in harness mode, the BCU's own figures (label unit).
if(TARGET abs_rt_timing)
  abs_add_gtest(test_rt_judge LABEL unit SOURCES test_rt_judge.cpp LIBS abs_rt_timing)
endif()

# The BCU processes do not link the plant (label unit, well under a second).
if(TARGET abs-bcu AND TARGET abs-plant)
  add_test(NAME bcu_links_no_plant
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_bcu_no_plant.sh ${CMAKE_NM} $<TARGET_FILE:abs-plant>
                   $<TARGET_FILE:abs-bcu> $<TARGET_FILE:abs-replay-bcu>)
  set_tests_properties(bcu_links_no_plant PROPERTIES LABELS unit TIMEOUT 60)
endif()

# A bcu_hang is run in-process only: the rig refuses to give a BCU process a
# scenario with one, naming the file (label unit); a BCU process refuses a
# scenario for a parameter file, naming the key it does not know.
if(TARGET abs-plant)
  add_test(NAME abs-plant_refuses_bcu_hang_for_a_bcu_process
           COMMAND sh -c "$<TARGET_FILE:abs-plant> '${PROJECT_SOURCE_DIR}/hil/scenarios/faults/bcu_hang.toml' --write-bcu-params '${CMAKE_CURRENT_BINARY_DIR}/hang_bcu.toml'; echo \"rc=$?\""
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(abs-plant_refuses_bcu_hang_for_a_bcu_process PROPERTIES LABELS unit TIMEOUT 30
    PASS_REGULAR_EXPRESSION "bcu_hang.toml: a bcu_hang fault runs with the in-process BCU only.*rc=2")
endif()
if(TARGET abs-bcu AND TARGET abs-replay-bcu)
  foreach(prog abs-bcu abs-replay-bcu)
    add_test(NAME ${prog}_refuses_a_scenario
             COMMAND sh -c "$<TARGET_FILE:${prog}> '${PROJECT_SOURCE_DIR}/hil/scenarios/dry.toml' < /dev/null; echo \"rc=$?\""
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(${prog}_refuses_a_scenario PROPERTIES LABELS unit TIMEOUT 30
      PASS_REGULAR_EXPRESSION "dry.toml: [a-z]+: unknown key \\(allowed: algorithm n_wheels.*rc=2")
  endforeach()
endif()

# BCU parameter files: the reference against the built-in set and the aircraft,
# every scenario's resolved file read back bit for bit, the refusals (label unit).
if(TARGET abs_scenario)
  abs_add_gtest(test_bcu_config LABEL unit SOURCES test_bcu_config.cpp LIBS abs_scenario)
  target_compile_definitions(test_bcu_config PRIVATE ABS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The one table of [controller] keys against the firmware, the loader and the docs (label unit, < 1 s).
if(TARGET abs_scenario)
  abs_add_gtest(test_controller_keys LABEL unit SOURCES test_controller_keys.cpp LIBS abs_scenario)
  target_compile_definitions(test_controller_keys PRIVATE ABS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
