# Host plant: aircraft, wheels, tyres, EMA/EMAC, sensors (C++17, Eigen).
# Physics only: it takes an abs_plant::PlantConfig and knows nothing of scenario
# files, controllers or injected faults (those are the harness's, hil/).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# The plant's configuration: its types, the reference configuration, the
# [aircraft] key ranges and the tyre coefficients' validation, without the
# model. The scenario loader (hil/, abs_scenario) builds on this alone, so
# that a process that reads scenarios (abs-bcu) does not link the plant.
add_library(abs_plant_config STATIC
  src/plant_config.cpp
  src/tyre_params.cpp
)
target_include_directories(abs_plant_config PUBLIC include)
target_compile_features(abs_plant_config PUBLIC cxx_std_17)
target_compile_options(abs_plant_config PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
# The scenario loader reads this file first; a scenario may point elsewhere with
# [scenario] aircraft_file = "..." (relative to the scenario file).
target_compile_definitions(abs_plant_config PRIVATE
  ABS_PLANT_REFERENCE_AIRCRAFT="${CMAKE_CURRENT_SOURCE_DIR}/params/reference_aircraft.toml")

add_library(abs_plant STATIC
  src/tyre.cpp
  src/plant.cpp
  src/oracle.cpp
)
target_include_directories(abs_plant PUBLIC include)
target_compile_features(abs_plant PUBLIC cxx_std_17)
target_compile_options(abs_plant PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_link_libraries(abs_plant PUBLIC abs_plant_config Eigen3::Eigen)

# The plant as an FMI 2.0 co-simulation FMU (docs/fmu.md); the library above stays physics only.
option(ABS_BUILD_FMU "Build the plant FMU (plant_host/fmu) and its tests" ON)
if(ABS_BUILD_FMU)
  add_subdirectory(fmu)
endif()
