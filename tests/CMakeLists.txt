# GoogleTest (Debian's libgtest-dev) driven by ctest. Labels:
#   unit         one suite per firmware / plant module
#   closed_loop  plant + firmware in one process, physics asserted; the property checker (properties/)
#   fmu          the plant as an FMI 2.0 FMU, through fmpy (fmu/, docs/fmu.md)
find_package(GTest REQUIRED)
include(GoogleTest)

# abs_add_gtest(<name> LABEL <label> SOURCES <files...> LIBS <targets...>)
# Tests link only what they test: a test of a module links that module, not the harness.
function(abs_add_gtest name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  # The test sources themselves at -O0: the time of a closed-loop test is spent in
  # the libraries (firmware, plant, harness: -O2 in the host preset), and gtest
  # sources compile about three times faster unoptimised.
  target_compile_options(${name} PRIVATE -O0)
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(unit)
add_subdirectory(ci)
add_subdirectory(dsp)
if(ABS_BUILD_HOST)
  add_subdirectory(plant)
  add_subdirectory(closed_loop)
  add_subdirectory(properties)
  add_subdirectory(faults)
  add_subdirectory(campaign)
  add_subdirectory(hil)
  add_subdirectory(bus_tools)
  add_subdirectory(vm)
  add_subdirectory(frama)
  if(ABS_BUILD_FMU)
    add_subdirectory(fmu)
  endif()
endif()
