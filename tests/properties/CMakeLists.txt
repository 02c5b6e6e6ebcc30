# Safety properties (hil/include/abs_hil/properties.hpp), label closed_loop:
# the checker on synthetic runs, then every scenario of hil/scenarios/pilot/.
abs_add_gtest(test_properties LABEL closed_loop SOURCES test_properties.cpp LIBS abs_hil)
target_compile_definitions(test_properties PRIVATE ABS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/hil/scenarios")
target_compile_options(test_properties PRIVATE -Wall -Wextra -Wpedantic -Wshadow)

abs_add_gtest(test_pilot_scenarios LABEL closed_loop SOURCES test_pilot_scenarios.cpp LIBS abs_hil)
target_compile_definitions(test_pilot_scenarios PRIVATE ABS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/hil/scenarios")
target_compile_options(test_pilot_scenarios PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
