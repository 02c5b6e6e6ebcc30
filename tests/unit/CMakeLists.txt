# Firmware unit tests (label unit), one suite per module.
abs_add_gtest(test_abs_math LABEL unit SOURCES test_abs_math.cpp LIBS abs_firmware)
abs_add_gtest(test_messages LABEL unit SOURCES test_messages.cpp LIBS abs_firmware)
abs_add_gtest(test_control_laws LABEL unit SOURCES test_control_laws.cpp LIBS abs_firmware)
abs_add_gtest(test_etm LABEL unit SOURCES test_etm.cpp LIBS abs_firmware)
# The DBC file and messages.h describe the same message set (cantools).
add_test(NAME dbc_matches_messages_h
         COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_dbc.py
                 --dbc ${CMAKE_SOURCE_DIR}/docs/abs.dbc
                 --header ${CMAKE_SOURCE_DIR}/firmware/include/abs/messages.h)
set_tests_properties(dbc_matches_messages_h PROPERTIES LABELS unit)
# ... and that check fails on a DBC that lacks a message, and without its harness header.
add_test(NAME dbc_check_catches COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_dbc_catches.py)
set_tests_properties(dbc_check_catches PROPERTIES LABELS unit)
abs_add_gtest(test_bcu LABEL unit SOURCES test_bcu.cpp LIBS abs_firmware)
abs_add_gtest(test_fault_output LABEL unit SOURCES test_fault_output.cpp LIBS abs_firmware)
abs_add_gtest(test_param_checks LABEL unit SOURCES test_param_checks.cpp LIBS abs_firmware)
abs_add_gtest(test_slip_reference LABEL unit SOURCES test_slip_reference.cpp LIBS abs_firmware)
abs_add_gtest(test_slcan_codec LABEL unit SOURCES test_slcan_codec.cpp LIBS abs_hal_common)
