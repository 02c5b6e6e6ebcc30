# The CI gates' own test (label unit): the skip gate on a fixture project, and .ci/run
# failing on a broken phase (tests/ci/test_ci_gates.sh).
add_test(NAME ci.gates COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_ci_gates.sh ${PROJECT_SOURCE_DIR}
                               ${CMAKE_CURRENT_BINARY_DIR}/gates)
set_tests_properties(ci.gates PROPERTIES LABELS unit TIMEOUT 120)
