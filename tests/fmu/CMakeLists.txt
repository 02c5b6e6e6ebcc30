# The plant FMU (label fmu, docs/fmu.md): fmpy validates and simulates it, the
# FMU's trajectory equals abs_plant::Plant driven directly, bad parameters give
# fmi2Error. Run through the venv's python (fmpy, cmake/install-deps.sh).
if(TARGET abs-plant-fmu)
  add_executable(abs-plant-fmu-ref plant_reference_main.cpp)
  target_link_libraries(abs-plant-fmu-ref PRIVATE abs_plant abs_scenario)  # scenario files: the harness's loader

  set(_args "")
  if(ABS_SANITIZE)  # the binary then needs the sanitizer runtimes and libstdc++
    list(APPEND _args --sanitized)
  endif()
  if(TARGET abs-sim)  # the recorded command sequence of matches_plant comes from an abs-sim run
    list(APPEND _args --sim $<TARGET_FILE:abs-sim>)
  endif()
  set(_cases model_description simulate matches_plant table1_runways bad_parameters)
  if(ABS_SANITIZE)
    # Under ASan + UBSan: every FMI entry point, the error paths and all tyre
    # models (about 9 s); the two long numeric runs (25 s under ASan) are in the
    # plain suite only.
    set(_cases model_description table1_runways bad_parameters)
  endif()
  foreach(case ${_cases})
    add_test(NAME fmu.${case}
             COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fmu_tests.py ${case}
                     --fmu ${ABS_PLANT_FMU} --ref $<TARGET_FILE:abs-plant-fmu-ref>
                     --src ${PROJECT_SOURCE_DIR} ${_args})
    set_tests_properties(fmu.${case} PROPERTIES LABELS fmu TIMEOUT 60)
  endforeach()
  if(ABS_SANITIZE)
    # The instrumented FMU is loaded into an uninstrumented python: the ASan
    # runtime has to be the first library of the process. Python's own
    # allocations at exit are not this project's leaks.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE _libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(TRANSFORM _cases PREPEND "fmu.")
    set_tests_properties(${_cases} PROPERTIES ENVIRONMENT "LD_PRELOAD=${_libasan};ASAN_OPTIONS=detect_leaks=0")
  endif()
else()
  # No FMI headers (no fmpy in the venv): a failure, as any missing dependency is
  # (cmake/install-deps.sh installs fmpy), never a skip or a pass.
  add_test(NAME fmu.not_built
           COMMAND sh -c "echo 'FAIL: abs-plant-fmu not built: no fmpy in ${ABS_PYTHON} (run cmake/install-deps.sh, reconfigure)'; exit 1")
  set_tests_properties(fmu.not_built PROPERTIES LABELS fmu)
endif()
