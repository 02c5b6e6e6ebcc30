# DSP-path checks (label dsp): the F28335 shim on the host register model,
# cppcheck with the C28x platform file, and the Cortex-M4F cross build.
abs_add_gtest(test_c28x_shim LABEL dsp SOURCES test_c28x_shim.cpp LIBS abs_c28x_shim_host)

# cppcheck with the C28x platform file over firmware/ and hal/c28x/: any
# finding fails; a missing cppcheck fails too (it is a required CI check).
find_program(ABS_CPPCHECK cppcheck)
add_test(NAME cppcheck_c28x
         COMMAND ${CMAKE_COMMAND} -DCPPCHECK=${ABS_CPPCHECK} -DSRC=${CMAKE_SOURCE_DIR}
                 -P ${CMAKE_SOURCE_DIR}/cmake/run-cppcheck.cmake)
set_tests_properties(cppcheck_c28x PROPERTIES LABELS dsp)

# The target C under clang with the project's warnings as errors and -Wshorten-64-to-32
# (tests/dsp/check_clang_warnings.sh; clang is installed for the fuzzers).
find_program(ABS_CLANG NAMES clang clang-14)
add_test(NAME clang_warnings_target
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_clang_warnings.sh ${ABS_CLANG} ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/clang-warnings)
set_tests_properties(clang_warnings_target PROPERTIES LABELS dsp TIMEOUT 120)

# MISRA C:2012 (docs/misra.md): cppcheck's misra addon over firmware/, hal/c28x/
# and hal/app/ in the F28335 image view and the register-model view; fails on
# any finding not covered by tests/dsp/misra/deviations.txt, on an entry there
# that covers nothing, and when cppcheck is missing. About 20 s here (two full
# cppcheck runs). The second test shows that the check can fail (about 2 s).
add_test(NAME cppcheck_misra
         COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/misra/check_misra.py
                 --cppcheck ${ABS_CPPCHECK} --src ${CMAKE_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/misra)
set_tests_properties(cppcheck_misra PROPERTIES LABELS dsp TIMEOUT 300)
add_test(NAME cppcheck_misra_detects
         COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/misra/check_misra.py
                 --cppcheck ${ABS_CPPCHECK} --src ${CMAKE_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/misra-selftest --doc none
                 --deviations ${CMAKE_CURRENT_SOURCE_DIR}/misra/selftest/deviations.txt
                 --files tests/dsp/misra/selftest/bad.c)
set_tests_properties(cppcheck_misra_detects PROPERTIES LABELS dsp TIMEOUT 120
  PASS_REGULAR_EXPRESSION "15\\.5 +1 +1.*not covered by a deviation: tests/dsp/misra/selftest/bad\\.c:16:[0-9]+: misra-c2012-12\\.1.*stale deviation \\(matches nothing\\) tests/dsp/misra/selftest/deviations\\.txt:3: 17\\.7")

# Cortex-M4F cross build of the firmware (arm-m4f preset) in a sub-build:
# no double-precision helpers, sizes and the BCU step's stack frame printed.
add_test(NAME arm_m4f_build
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_arm_m4f.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/arm-m4f)
set_tests_properties(arm_m4f_build PROPERTIES LABELS dsp TIMEOUT 600 FIXTURES_SETUP arm_m4f_image)

# The same image under QEMU (MPS2-AN386, Cortex-M4 with FPU): closed-loop
# self-test of the BCU against a tiny embedded plant, result over semihosting.
find_program(ABS_QEMU_ARM qemu-system-arm)
if(ABS_QEMU_ARM)
  set(_qemu_cmd ${ABS_QEMU_ARM} -M mps2-an386 -nographic -semihosting -monitor none -serial none
                -kernel ${CMAKE_BINARY_DIR}/arm-m4f/hal/arm_m4f/abs_bcu_m4f.elf)
else()
  set(_qemu_cmd ${CMAKE_COMMAND} -E echo "m4f_qemu_selftest: qemu-system-arm not found (apt-get install qemu-system-arm)")
endif()
add_test(NAME m4f_qemu_selftest COMMAND ${_qemu_cmd})
set_tests_properties(m4f_qemu_selftest PROPERTIES LABELS dsp TIMEOUT 120
                     FIXTURES_REQUIRED arm_m4f_image PASS_REGULAR_EXPRESSION "SELFTEST PASS")

# Worst-case stack of the period task (c28x_timer0_isr -> c28x_bcu_period ->
# firmware) from the M4F objects' -fcallgraph-info=su and the PIL image's
# disassembly: no recursion, no unresolved indirect call, within the M4F
# image's stack and the F28335 estimate within --stack_size=0x400 words
# (docs/dsp.md "Worst-case stack"). The second test shows the check can fail.
set(_stack_cmd ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/stack_bound.py
    --build ${CMAKE_BINARY_DIR}/arm-m4f --elf ${CMAKE_BINARY_DIR}/arm-m4f/hal/arm_m4f/abs_bcu_m4f_pil.elf
    --infeasible __ieee754_rem_pio2f:__kernel_rem_pio2f)
add_test(NAME m4f_stack_bound COMMAND ${_stack_cmd} --json ${CMAKE_BINARY_DIR}/arm-m4f/stack_bound.json)
set_tests_properties(m4f_stack_bound PROPERTIES LABELS dsp TIMEOUT 60 FIXTURES_REQUIRED arm_m4f_image)
add_test(NAME m4f_stack_bound_detects_overflow COMMAND ${_stack_cmd} --c28x-stack-words 256)
set_tests_properties(m4f_stack_bound_detects_overflow PROPERTIES LABELS dsp TIMEOUT 60
                     FIXTURES_REQUIRED arm_m4f_image
                     PASS_REGULAR_EXPRESSION "FAIL: F28335 estimate [0-9]+ words exceeds --stack_size 256 words")

# Code and data size of the PIL image (the F28335 task on the M4F) against the
# budgets of docs/dsp.md "Code and data size".
add_test(NAME m4f_size_budget
         COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/size_budget.py
                 --map ${CMAKE_BINARY_DIR}/arm-m4f/hal/arm_m4f/abs_bcu_m4f_pil.map
                 --elf ${CMAKE_BINARY_DIR}/arm-m4f/hal/arm_m4f/abs_bcu_m4f_pil.elf)
set_tests_properties(m4f_size_budget PROPERTIES LABELS dsp TIMEOUT 60 FIXTURES_REQUIRED arm_m4f_image)

# Processor in the loop (docs/dsp.md): the M4F image running the F28335 task
# under QEMU, abs-plant in lockstep over SLCAN on the emulated UART, dry and
# wet stops against abs-sim (= host lockstep), instructions per period.
# 30 to 50 s of wall time each (dry, wet) here: also labelled pil, so that the
# ASan and coverage passes can leave them out (-LE pil); the target image does
# not change under the host's sanitizers.
if(TARGET abs-plant AND TARGET abs-sim)
  foreach(scn dry wet)
    add_test(NAME m4f_pil_${scn}
             COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_pil.py --build ${CMAKE_BINARY_DIR}
                     --elf ${CMAKE_BINARY_DIR}/arm-m4f/hal/arm_m4f/abs_bcu_m4f_pil.elf
                     --scenario ${PROJECT_SOURCE_DIR}/hil/scenarios/${scn}.toml
                     --out ${CMAKE_BINARY_DIR}/arm-m4f/pil)
    set_tests_properties(m4f_pil_${scn} PROPERTIES LABELS "dsp;pil" TIMEOUT 600
                         FIXTURES_REQUIRED arm_m4f_image)
  endforeach()
endif()
# The image refuses a parameter set of another size (about 1 s).
add_test(NAME m4f_pil_refuses_foreign_params
         COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_pil.py --refusal-check
                 --elf ${CMAKE_BINARY_DIR}/arm-m4f/hal/arm_m4f/abs_bcu_m4f_pil.elf)
set_tests_properties(m4f_pil_refuses_foreign_params PROPERTIES LABELS dsp TIMEOUT 60
                     FIXTURES_REQUIRED arm_m4f_image)

# The size limit of a function (issue 26; docs/architecture.md): no function in
# firmware/ over 60 lines, none in hil/ over 100 (tests/dsp/function_length.py).
# The third test shows that the check can fail, on a C and a C++ fixture (a
# lambda, a namespace, a constructor's initialiser list).
add_test(NAME function_length_firmware
         COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/function_length.py --limit 60 ${CMAKE_SOURCE_DIR}/firmware)
add_test(NAME function_length_hil
         COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/function_length.py --limit 100 ${CMAKE_SOURCE_DIR}/hil)
set_tests_properties(function_length_firmware function_length_hil PROPERTIES LABELS dsp TIMEOUT 60)
add_test(NAME function_length_detects
         COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/function_length.py --limit 60
                 ${CMAKE_CURRENT_SOURCE_DIR}/function_length_selftest)
set_tests_properties(function_length_detects PROPERTIES LABELS dsp TIMEOUT 60
  PASS_REGULAR_EXPRESSION "66  Counter::add  [^\n]*nested\\.cpp:15\n +62  too_long  [^\n]*long\\.c:5\n.*2 of 5 functions over 60 lines")
