# Closed-loop tests (label closed_loop): plant and firmware together, physics asserted.
abs_add_gtest(test_closed_loop LABEL closed_loop SOURCES test_closed_loop.cpp LIBS abs_hil)
target_compile_definitions(test_closed_loop PRIVATE ABS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/hil/scenarios")

add_test(NAME abs_sim_refuses_bad_scenarios
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_abs_sim_cli.sh $<TARGET_FILE:abs-sim> ${PROJECT_SOURCE_DIR}/hil/scenarios)
set_tests_properties(abs_sim_refuses_bad_scenarios PROPERTIES LABELS closed_loop)

abs_add_gtest(test_auto_reference LABEL closed_loop SOURCES test_auto_reference.cpp LIBS abs_hil)
target_compile_definitions(test_auto_reference PRIVATE ABS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/hil/scenarios")

add_test(NAME abs_sim_properties
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_abs_sim_properties.sh $<TARGET_FILE:abs-sim> ${PROJECT_SOURCE_DIR}/hil/scenarios)
set_tests_properties(abs_sim_properties PROPERTIES LABELS closed_loop)

# The closed-loop driver behind its link interface (about 0.5 s).
abs_add_gtest(test_loop_driver LABEL closed_loop SOURCES test_loop_driver.cpp LIBS abs_hil)
abs_add_gtest(test_emac_pedal_path LABEL closed_loop SOURCES test_emac_pedal_path.cpp LIBS abs_hil)
target_compile_definitions(test_emac_pedal_path PRIVATE ABS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/hil/scenarios")
target_compile_definitions(test_loop_driver PRIVATE ABS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/hil/scenarios")

# The JSON writer of the record, properties and timing files (label unit, well under a second).
abs_add_gtest(test_record_json LABEL unit SOURCES test_record_json.cpp LIBS abs_hil)
