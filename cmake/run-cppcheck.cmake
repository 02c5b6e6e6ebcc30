# cppcheck of firmware/, hal/c28x/ and hal/app/ (the BCU task) for the C28x (ctest: cppcheck_c28x, label dsp).
#   cmake -DCPPCHECK=<path or NOTFOUND> -DSRC=<source dir> -P run-cppcheck.cmake
# Two configurations, both with the C28x platform file (16-bit char and int,
# 32-bit long, float and double): the device build (__TMS320C28XX__, as cl2000
# defines it) and the register-model build of the shim. Any finding fails.
if(NOT CPPCHECK OR CPPCHECK MATCHES "NOTFOUND$")
  message(FATAL_ERROR "cppcheck_c28x: cppcheck was not found at configure time. "
                      "Install it (apt-get install cppcheck, or cmake/install-deps.sh) and re-run cmake.")
endif()

set(common
  --platform=${SRC}/cmake/c28x-platform.xml
  --enable=warning,portability
  --std=c99 --language=c
  --error-exitcode=1 --inline-suppr --quiet
  -I ${SRC}/firmware/include -I ${SRC}/hal/include -I ${SRC}/hal/app/include -I ${SRC}/hal/c28x)

execute_process(COMMAND ${CPPCHECK} --version OUTPUT_VARIABLE ver OUTPUT_STRIP_TRAILING_WHITESPACE)
message(STATUS "${ver}, platform ${SRC}/cmake/c28x-platform.xml")

# 1. device build: the TI compiler's predefined macros, its keywords blanked
execute_process(
  COMMAND ${CPPCHECK} ${common}
          -D__TMS320C28XX__=1 -D__TI_COMPILER_VERSION__=22006001 -D__cregister= -D__interrupt=
          -i ${SRC}/hal/c28x/regmodel
          ${SRC}/firmware/src ${SRC}/hal/c28x ${SRC}/hal/app
  RESULT_VARIABLE rc1)
# 2. register-model build (what tests/dsp runs), regmodel included
execute_process(
  COMMAND ${CPPCHECK} ${common} -U__TMS320C28XX__
          ${SRC}/firmware/src ${SRC}/hal/c28x ${SRC}/hal/app
  RESULT_VARIABLE rc2)

if(NOT rc1 EQUAL 0 OR NOT rc2 EQUAL 0)
  message(FATAL_ERROR "cppcheck_c28x: findings above (device build rc=${rc1}, register-model build rc=${rc2})")
endif()
message(STATUS "cppcheck_c28x: no findings in firmware/, hal/c28x/ and hal/app/ (device and register-model builds)")
