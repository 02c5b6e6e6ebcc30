cmake_minimum_required(VERSION 3.25)
project(abs_bcu VERSION 0.1.0 LANGUAGES C CXX)

# Anti-skid brake control unit: firmware (C99), HAL, host plant (C++17) and HIL harness.
# Presets in CMakePresets.json: host (Debug at -O2 + tests), asan (ASan + UBSan), coverage, release (benchmarks).

option(ABS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ABS_BUILD_HOST  "Build the host-side plant, simulator and harness (C++17, Eigen)" ON)
option(ABS_SANITIZE    "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ccache, when installed (cmake/install-deps.sh installs it): the trees of the
# presets share one cache, so what another tree compiled with the same flags is
# not compiled again (CI: the coverage tree's C++, compiled as in the host tree).
# The cache is keyed on paths relative to the source tree (CCACHE_BASEDIR) and
# not on the build directory (CCACHE_NOHASHDIR): an object taken from another
# tree keeps that tree's directory in its debug information. Not for the C of a
# --coverage tree (its .gcno files name their build directory) nor for cross
# compilers (cl2000 is not a compiler ccache knows). -DABS_CCACHE=OFF turns it off.
option(ABS_CCACHE "Compile through ccache when it is installed" ON)
if(ABS_CCACHE AND NOT CMAKE_CROSSCOMPILING)
  find_program(ABS_CCACHE_PROGRAM ccache)
  if(ABS_CCACHE_PROGRAM)
    set(_abs_launcher ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=true
        ${ABS_CCACHE_PROGRAM})
    if(NOT CMAKE_CXX_COMPILER_LAUNCHER)
      set(CMAKE_CXX_COMPILER_LAUNCHER ${_abs_launcher})
    endif()
    if(NOT CMAKE_C_COMPILER_LAUNCHER AND NOT CMAKE_C_FLAGS MATCHES "coverage")
      set(CMAKE_C_COMPILER_LAUNCHER ${_abs_launcher})
    endif()
  endif()
endif()

if(ABS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Flags every firmware translation unit is held to (issue 2, DEVELOPERS.md).
set(ABS_FIRMWARE_C_FLAGS
    -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow
    -Wstrict-prototypes -Wmissing-prototypes -Werror)
# Cross toolchains whose compiler takes other flags (cl2000) supply their own set.
if(DEFINED ABS_FIRMWARE_C_FLAGS_OVERRIDE)
  set(ABS_FIRMWARE_C_FLAGS ${ABS_FIRMWARE_C_FLAGS_OVERRIDE})
endif()

# The project's one Python home (cmake/install-deps.sh makes it).
set(ABS_PYTHON "${CMAKE_SOURCE_DIR}/build/pyvenv/bin/python" CACHE FILEPATH "Python with cantools, matplotlib, numpy")

add_subdirectory(firmware)
add_subdirectory(hal)

if(ABS_BUILD_HOST)
  add_subdirectory(plant_host)
  add_subdirectory(hil)
endif()

if(ABS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
