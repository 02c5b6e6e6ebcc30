# Plant unit tests (label unit). The scenario loader they read files with is the
# harness's (abs_scenario, hil/src/scenario.cpp); test_plant_scenario tests it.
set(ABS_PLANT_TEST_DEFS
  ABS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/hil/scenarios")

abs_add_gtest(test_plant_tyre LABEL unit SOURCES test_tyre.cpp LIBS abs_plant)
abs_add_gtest(test_plant_scenario LABEL unit SOURCES test_scenario.cpp LIBS abs_scenario abs_plant)
abs_add_gtest(test_plant_dynamics LABEL unit SOURCES test_dynamics.cpp LIBS abs_plant abs_scenario)
abs_add_gtest(test_plant_oracle LABEL unit SOURCES test_oracle.cpp LIBS abs_plant abs_scenario)
abs_add_gtest(test_plant_sensors LABEL unit SOURCES test_sensors.cpp LIBS abs_plant abs_scenario)
foreach(t test_plant_scenario test_plant_oracle test_plant_dynamics test_plant_sensors)
  target_compile_definitions(${t} PRIVATE ${ABS_PLANT_TEST_DEFS})
endforeach()
