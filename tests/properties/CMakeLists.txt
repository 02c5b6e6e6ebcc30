# Safety properties (hil/include/abs_hil/properties.hpp), label closed_loop:
# the checker on synthetic runs, then every scenario of hil/scenarios/pilot/ and surprise/.
abs_add_gtest(test_properties LABEL closed_loop SOURCES test_properties.cpp LIBS abs_hil)
target_compile_definitions(test_properties PRIVATE ABS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/hil/scenarios")
target_compile_options(test_properties PRIVATE -Wall -Wextra -Wpedantic -Wshadow)

abs_add_gtest(test_scenario_properties LABEL closed_loop SOURCES test_scenario_properties.cpp LIBS abs_hil)
target_compile_definitions(test_scenario_properties PRIVATE ABS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/hil/scenarios")
target_compile_options(test_scenario_properties PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
