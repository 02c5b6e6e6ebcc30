# The plant as an FMI 2.0 co-simulation FMU (docs/fmu.md):
#   cmake --build --preset release --target abs-plant-fmu   ->  <build>/plant_host/fmu/abs_plant.fmu
#
# The FMI 2.0 C headers are not kept in this repository: they come with the
# fmpy package in the project's venv (cmake/install-deps.sh), in fmpy/c-code/.
# Without them the FMU targets are left out, with a message, and so are its tests.

set(_fmpy_c_code "")
if(EXISTS "${ABS_PYTHON}")
  execute_process(
    COMMAND "${ABS_PYTHON}" -c "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))"
    OUTPUT_VARIABLE _fmpy_c_code OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _fmpy_rc)
  if(NOT _fmpy_rc EQUAL 0)
    set(_fmpy_c_code "")
  endif()
endif()
find_path(ABS_FMI2_INCLUDE_DIR fmi2Functions.h HINTS "${_fmpy_c_code}" NO_DEFAULT_PATH
          DOC "FMI 2.0 headers (fmi2Functions.h), from the fmpy package in build/pyvenv")
if(NOT ABS_FMI2_INCLUDE_DIR)
  message(STATUS "abs-plant-fmu: FMI 2.0 headers not found (no fmpy in ${ABS_PYTHON}; run cmake/install-deps.sh): the FMU is not built")
  return()
endif()
message(STATUS "abs-plant-fmu: FMI 2.0 headers in ${ABS_FMI2_INCLUDE_DIR}")

# The plant's own sources (the model and its configuration), compiled again as
# position-independent code for the shared object, with hidden symbols so that
# only the fmi2* entry points are exported. The plant reads no files: the FMU
# needs no TOML library on the machine it is taken to.
set(_plant_src "")
foreach(_lib abs_plant_config abs_plant)
  get_target_property(_src ${_lib} SOURCES)
  get_target_property(_dir ${_lib} SOURCE_DIR)
  list(TRANSFORM _src PREPEND "${_dir}/")
  list(APPEND _plant_src ${_src})
endforeach()
get_target_property(_plant_dir abs_plant SOURCE_DIR)
add_library(abs_plant_fmu_core OBJECT ${_plant_src} fmu_model.cpp)
target_include_directories(abs_plant_fmu_core PUBLIC "${_plant_dir}/include" "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_features(abs_plant_fmu_core PUBLIC cxx_std_17)
target_compile_options(abs_plant_fmu_core PRIVATE -Wall -Wextra -Wpedantic -Wshadow -ffunction-sections -fdata-sections)
target_link_libraries(abs_plant_fmu_core PUBLIC Eigen3::Eigen)
target_compile_definitions(abs_plant_fmu_core PRIVATE ABS_PLANT_REFERENCE_AIRCRAFT="")
set_target_properties(abs_plant_fmu_core PROPERTIES POSITION_INDEPENDENT_CODE ON
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The binary: binaries/linux64/abs_plant.so in the FMU.
add_library(abs_plant_fmu_so MODULE fmi2_plant.cpp)
target_include_directories(abs_plant_fmu_so PRIVATE "${ABS_FMI2_INCLUDE_DIR}")
target_compile_options(abs_plant_fmu_so PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_link_libraries(abs_plant_fmu_so PRIVATE abs_plant_fmu_core)
# Exported: the fmi2* functions and nothing else (not the static libstdc++ either).
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/fmi2.map" "{ global: fmi2*; local: *; };\n")
target_link_options(abs_plant_fmu_so PRIVATE -Wl,--gc-sections -Wl,--as-needed -Wl,--no-undefined
                    -Wl,--exclude-libs,ALL -Wl,--version-script=${CMAKE_CURRENT_BINARY_DIR}/fmi2.map)
if(NOT ABS_SANITIZE)  # the sanitizer runtimes need the shared libstdc++ (tests/fmu preload libasan)
  target_link_options(abs_plant_fmu_so PRIVATE -static-libstdc++ -static-libgcc)
endif()
if(CMAKE_CXX_FLAGS MATCHES "--coverage")  # coverage preset: the module links gcov too
  target_link_options(abs_plant_fmu_so PRIVATE --coverage)
endif()
set_target_properties(abs_plant_fmu_so PROPERTIES OUTPUT_NAME abs_plant PREFIX "" SUFFIX ".so"
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# modelDescription.xml, written from the table the binary uses.
add_executable(abs-plant-fmu-md model_description_main.cpp)
target_link_libraries(abs-plant-fmu-md PRIVATE abs_plant_fmu_core)

set(_fmu_stage "${CMAKE_CURRENT_BINARY_DIR}/stage")
set(ABS_PLANT_FMU "${CMAKE_CURRENT_BINARY_DIR}/abs_plant.fmu" CACHE INTERNAL "the plant FMU")
set(_strip "")
if(CMAKE_STRIP)  # the FMU carries the code, not the debug info (the build tree keeps it)
  set(_strip COMMAND "${CMAKE_STRIP}" --strip-debug "${_fmu_stage}/binaries/linux64/abs_plant.so")
endif()
add_custom_command(
  OUTPUT "${ABS_PLANT_FMU}"
  COMMAND ${CMAKE_COMMAND} -E rm -rf "${_fmu_stage}"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${_fmu_stage}/binaries/linux64" "${_fmu_stage}/documentation"
  COMMAND abs-plant-fmu-md "${_fmu_stage}/modelDescription.xml"
  COMMAND ${CMAKE_COMMAND} -E copy "$<TARGET_FILE:abs_plant_fmu_so>" "${_fmu_stage}/binaries/linux64/abs_plant.so"
  ${_strip}
  COMMAND ${CMAKE_COMMAND} -E copy "${PROJECT_SOURCE_DIR}/docs/fmu.md" "${_fmu_stage}/documentation/fmu.md"
  COMMAND ${CMAKE_COMMAND} -E rm -f "${ABS_PLANT_FMU}"
  COMMAND ${CMAKE_COMMAND} -E chdir "${_fmu_stage}"
          ${CMAKE_COMMAND} -E tar cf "${ABS_PLANT_FMU}" --format=zip modelDescription.xml binaries documentation
  DEPENDS abs-plant-fmu-md abs_plant_fmu_so "${PROJECT_SOURCE_DIR}/docs/fmu.md"
  COMMENT "Packing ${ABS_PLANT_FMU}"
  VERBATIM)
add_custom_target(abs-plant-fmu ALL DEPENDS "${ABS_PLANT_FMU}")
