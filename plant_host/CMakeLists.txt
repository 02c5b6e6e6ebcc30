# Host plant: aircraft, wheels, tyres, EMA/EMAC, sensors (C++17, Eigen).
# Self-contained: needs only Eigen3 and toml++ (Debian libeigen3-dev, libtomlplusplus-dev).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus 3 REQUIRED)

add_library(abs_plant STATIC
  src/tyre.cpp
  src/scenario.cpp
  src/plant.cpp
  src/oracle.cpp
)
target_include_directories(abs_plant PUBLIC include)
target_compile_features(abs_plant PUBLIC cxx_std_17)
target_compile_options(abs_plant PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_link_libraries(abs_plant PUBLIC Eigen3::Eigen PRIVATE tomlplusplus::tomlplusplus)
# load_scenario() reads this file first; a scenario may point elsewhere with
# [scenario] aircraft_file = "..." (relative to the scenario file).
target_compile_definitions(abs_plant PRIVATE
  ABS_PLANT_REFERENCE_AIRCRAFT="${CMAKE_CURRENT_SOURCE_DIR}/params/reference_aircraft.toml")

# The plant as an FMI 2.0 co-simulation FMU (docs/fmu.md); the library above stays physics only.
option(ABS_BUILD_FMU "Build the plant FMU (plant_host/fmu) and its tests" ON)
if(ABS_BUILD_FMU)
  add_subdirectory(fmu)
endif()
