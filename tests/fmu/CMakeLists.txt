# The plant FMU (label fmu, docs/fmu.md): fmpy validates and simulates it, the
# FMU's trajectory equals abs_plant::Plant driven directly, bad parameters give
# fmi2Error. Run through the venv's python (fmpy, cmake/install-deps.sh).
if(TARGET abs-plant-fmu)
  add_executable(abs-plant-fmu-ref plant_reference_main.cpp)
  target_link_libraries(abs-plant-fmu-ref PRIVATE abs_plant)

  set(_sim "")
  if(TARGET abs-sim)  # the recorded command sequence of matches_plant comes from an abs-sim run
    set(_sim --sim $<TARGET_FILE:abs-sim>)
  endif()
  foreach(case model_description simulate matches_plant table1_runways bad_parameters)
    add_test(NAME fmu.${case}
             COMMAND ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fmu_tests.py ${case}
                     --fmu ${ABS_PLANT_FMU} --ref $<TARGET_FILE:abs-plant-fmu-ref>
                     --src ${PROJECT_SOURCE_DIR} ${_sim})
    set_tests_properties(fmu.${case} PROPERTIES LABELS fmu TIMEOUT 60)
  endforeach()
elseif(NOT ABS_SANITIZE)
  # No FMI headers (no fmpy in the venv): shown as skipped, never as passed.
  add_test(NAME fmu.not_built
           COMMAND sh -c "echo 'abs-plant-fmu not built: no fmpy in ${ABS_PYTHON} (run cmake/install-deps.sh, reconfigure)'; exit 77")
  set_tests_properties(fmu.not_built PROPERTIES LABELS fmu SKIP_RETURN_CODE 77)
endif()
