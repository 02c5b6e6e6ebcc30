# Fault matrix (label faults): every [[fault]] kind of hil/scenarios/faults/
# in the in-process loop, plus the frame-rejection accounting of the BCU.
abs_add_gtest(test_fault_matrix LABEL faults SOURCES test_fault_matrix.cpp LIBS abs_hil)
target_compile_definitions(test_fault_matrix PRIVATE ABS_FAULT_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/hil/scenarios/faults")
abs_add_gtest(test_protections LABEL faults SOURCES test_protections.cpp LIBS abs_firmware)
# Off-nominal hazards of docs/safety.md (issue 12): hil/scenarios/hazards/.
abs_add_gtest(test_hazards LABEL faults SOURCES test_hazards.cpp LIBS abs_hil)
target_compile_definitions(test_hazards PRIVATE ABS_HAZARD_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/hil/scenarios/hazards")
# The ground observer's and the screw model's innovations over every scenario
# without a fault on what they judge (docs/safety.md section 2).
abs_add_gtest(test_residual_calibration LABEL faults SOURCES test_residual_calibration.cpp LIBS abs_hil)
target_compile_definitions(test_residual_calibration PRIVATE ABS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/hil/scenarios")
