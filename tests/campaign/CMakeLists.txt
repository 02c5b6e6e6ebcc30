# Dispersion campaign tests (label campaign; docs/campaign.md): abs-campaign
# (abs_tools.campaign in hil/python/abs_tools, Dask) driving the abs-sim of this build.
# Not for the asan preset (each stop is a separate abs-sim process: slow under
# the sanitizers and no C++ of its own to check): ctest --preset asan -LE campaign.
foreach(case determinism bad_files shrink resume hang cluster double)
  add_test(NAME campaign.${case}
           COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/campaign_tests.py ${case}
                   --sim $<TARGET_FILE:abs-sim> --src ${PROJECT_SOURCE_DIR})
  set_tests_properties(campaign.${case} PROPERTIES LABELS campaign TIMEOUT 300)
endforeach()
# The tools' abs-sim runner (abs_tools.sim.run_sim) keeps a scenario's own BCU
# parameter file when it runs the scenario from a temporary directory.
add_test(NAME tools.run_sim_bcu_parameters
         COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools_tests.py run_sim_bcu_parameters
                 --sim $<TARGET_FILE:abs-sim>)
set_tests_properties(tools.run_sim_bcu_parameters PROPERTIES LABELS campaign TIMEOUT 120)

# The issue-25 sensor-fault campaign (hil/campaigns/sensor_faults.toml): its
# generator draws every new kind into scenarios abs-sim accepts (all 20 stops
# run: "ok 20"); the violations are docs/campaign.md's to report, not gated.
add_test(NAME campaign.sensor_faults_runs
         COMMAND sh -c "rm -rf \"$1\" && exec \"$2\" -m abs_tools.campaign run \"$3\" --stops 20 --seed 3 --out \"$1\" --abs-sim \"$4\" --no-plots --no-shrink --workers 1"
                 sh ${CMAKE_CURRENT_BINARY_DIR}/sensor_faults_20 ${ABS_PYTHON}
                 ${PROJECT_SOURCE_DIR}/hil/campaigns/sensor_faults.toml
                 $<TARGET_FILE:abs-sim>)
set_tests_properties(campaign.sensor_faults_runs PROPERTIES LABELS campaign TIMEOUT 300 RUN_SERIAL ON
                     PASS_REGULAR_EXPRESSION "20 stops, [0-9]+ violating \\(ok 20\\)")
# each starts two worker processes: one at a time
set_tests_properties(campaign.determinism campaign.resume campaign.cluster campaign.shrink campaign.hang
                     campaign.double
                     PROPERTIES RUN_SERIAL ON)

# The issue's 300-stop envelope campaign (hil/campaigns/envelope.toml) for NSMCR,
# automatic and fixed reference: zero violating stops. Only in an optimised build
# (about a minute at -O2 on two cores; far longer at -O0): the release preset and
# the host preset (Debug type at -O2), so the README's test command runs it.
# ctest --preset host -L campaign_envelope
string(TOUPPER "${CMAKE_BUILD_TYPE}" _abs_bt)
if(CMAKE_BUILD_TYPE MATCHES "Rel" OR "${CMAKE_C_FLAGS_${_abs_bt}}" MATCHES "-O[23s]")
  add_test(NAME campaign.envelope_300
           COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/campaign_tests.py envelope
                   --sim $<TARGET_FILE:abs-sim> --src ${PROJECT_SOURCE_DIR})
  set_tests_properties(campaign.envelope_300 PROPERTIES LABELS "campaign;campaign_envelope" TIMEOUT 900
                       RUN_SERIAL ON)
  # The fault sweep of docs/safety.md section 2 (abs_tools.fault_sweep) on
  # one of its faults: the ground speed frozen with noise on it holds P1-P10
  # on the six runways (fixed and automatic reference); any violation fails.
  add_test(NAME campaign.fault_sweep_ground_freeze
           COMMAND ${ABS_PYTHON} -m abs_tools.fault_sweep
                   --abs-sim $<TARGET_FILE:abs-sim> --only g_freeze_n)
  set_tests_properties(campaign.fault_sweep_ground_freeze PROPERTIES LABELS campaign TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "aicy +g_freeze_n +violated - "
                       FAIL_REGULAR_EXPRESSION "violated P|error")
endif()
