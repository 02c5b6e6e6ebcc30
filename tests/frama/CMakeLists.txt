# Frama-C Eva over the BCU step (label frama; docs/verification.md "Run-time errors";
# Debian frama-c-base, installed by cmake/install-deps.sh): fails on an alarm the
# known list does not hold or a total over the ceiling. The second test shows that
# the check fails on an alarm it does not know: an empty list and a driver that
# breaks the slip law's input contract (eva_detects_main.c), at precision 1.
add_test(NAME frama_eva_bcu
         COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_eva.py --src ${PROJECT_SOURCE_DIR}
                 --out ${CMAKE_BINARY_DIR}/frama)
add_test(NAME frama_eva_detects
         COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_eva.py --src ${PROJECT_SOURCE_DIR}
                 --out ${CMAKE_BINARY_DIR}/frama_detects --known ${CMAKE_CURRENT_SOURCE_DIR}/eva_alarms_none.txt
                 --precision 1 --driver tests/frama/eva_detects_main.c)
set_tests_properties(frama_eva_bcu frama_eva_detects PROPERTIES LABELS frama TIMEOUT 600)
set_tests_properties(frama_eva_detects PROPERTIES
  PASS_REGULAR_EXPRESSION "FAIL: new alarm: [0-9]+ x non-finite float in abs_slip_blf_step.*FAIL")
