# The CI gates' own test (label unit): the skip gate on a fixture project, and .ci/run
# failing on a broken phase (tests/ci/test_ci_gates.sh).
add_test(NAME ci.gates COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_ci_gates.sh ${PROJECT_SOURCE_DIR}
                               ${CMAKE_CURRENT_BINARY_DIR}/gates)
set_tests_properties(ci.gates PROPERTIES LABELS unit TIMEOUT 120)

# Requirements traced to tests (docs/requirements.md): every requirement names a
# test of this build, every test a requirement names exists, every "Verifies:"
# claim under tests/ names a requirement; the matrix in requirements_matrix.md.
# Named ci.*: the sanitizer and coverage builds, which do not build every test,
# leave it out. The second test shows that the check can fail.
add_test(NAME ci.requirements
         COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_requirements.py --doc ${PROJECT_SOURCE_DIR}/docs/requirements.md
                 --src ${PROJECT_SOURCE_DIR} --ctest ${CMAKE_CTEST_COMMAND} --build ${CMAKE_BINARY_DIR}
                 --out ${CMAKE_BINARY_DIR}/requirements_matrix.md --exclude tests/ci/requirements_fixture)
add_test(NAME ci.requirements_detects
         COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_requirements.py
                 --doc ${CMAKE_CURRENT_SOURCE_DIR}/requirements_fixture/requirements.md
                 --src ${CMAKE_CURRENT_SOURCE_DIR}/requirements_fixture
                 --tests-list ${CMAKE_CURRENT_SOURCE_DIR}/requirements_fixture/tests.txt)
set_tests_properties(ci.requirements ci.requirements_detects PROPERTIES LABELS unit TIMEOUT 60)
set_tests_properties(ci.requirements_detects PROPERTIES
  PASS_REGULAR_EXPRESSION "BAD-3 names no regulation.*BAD-1: no test Suite.Missing in the build.*BAD-2 names no test.*claims\\.cpp:1: claims NOPE-7.*4 requirements, 2 distinct tests, 2 claims; FAIL")

# The HAL by role (docs/hal.md): no target includes another target's header
# (only the interfaces one publishes for another), no target's source is
# compiled into another; the second test shows that the check can fail.
add_test(NAME ci.hal_roles
         COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_hal_roles.py --src ${PROJECT_SOURCE_DIR})
add_test(NAME ci.hal_roles_detects
         COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_hal_roles.py
                 --src ${CMAKE_CURRENT_SOURCE_DIR}/hal_roles_fixture)
set_tests_properties(ci.hal_roles ci.hal_roles_detects PROPERTIES LABELS unit TIMEOUT 60)
set_tests_properties(ci.hal_roles_detects PROPERTIES
  PASS_REGULAR_EXPRESSION "pil.c:2: arm_m4f includes c28x_shim.h.*loop.c:1: loop includes hal_linux/frames.h.*CMakeLists.txt:2: compiles hal/linux/src/frames.c.*3 violations; FAIL")
