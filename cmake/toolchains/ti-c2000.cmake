# TI C2000 code generation tools (cl2000) for the TMS320F28335 (c28x preset).
#
# The compiler root comes from, in this order: -DC2000_CGT_ROOT=..., the
# environment variable C2000_CGT_ROOT (e.g. /opt/ti/ti-cgt-c2000_22.6.1.LTS).
# It must hold bin/cl2000, bin/ar2000, include/ and lib/ (libc.a, rts2800_fpu32.lib).
#
# Processor options: C28x core, FPU32 hardware single precision, large memory
# model; COFF ABI (the default of cl2000), where double is 32 bits like float.
# The link map (-m / --map_file) is written next to the .out.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR C28x)

if(NOT C2000_CGT_ROOT AND DEFINED ENV{C2000_CGT_ROOT})
  set(C2000_CGT_ROOT "$ENV{C2000_CGT_ROOT}")
endif()
set(C2000_CGT_ROOT "${C2000_CGT_ROOT}" CACHE PATH "TI C2000 code generation tools root (holds bin/cl2000)")
if(NOT C2000_CGT_ROOT OR NOT EXISTS "${C2000_CGT_ROOT}/bin/cl2000")
  message(FATAL_ERROR
    "ti-c2000.cmake: cl2000 not found. Set C2000_CGT_ROOT (environment or -D) to the "
    "C2000 code generation tools directory, the one that contains bin/cl2000. "
    "Current value: '${C2000_CGT_ROOT}'")
endif()
# try_compile projects see the same root.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES C2000_CGT_ROOT)

set(CMAKE_C_COMPILER   "${C2000_CGT_ROOT}/bin/cl2000")
set(CMAKE_CXX_COMPILER "${C2000_CGT_ROOT}/bin/cl2000")
set(CMAKE_ASM_COMPILER "${C2000_CGT_ROOT}/bin/cl2000")
set(CMAKE_AR           "${C2000_CGT_ROOT}/bin/ar2000" CACHE FILEPATH "TI archiver")

set(ABS_C2000_CPU_FLAGS "-v28 --float_support=fpu32 --large_memory_model")
set(CMAKE_C_FLAGS_INIT   "${ABS_C2000_CPU_FLAGS} --include_path=${C2000_CGT_ROOT}/include")
set(CMAKE_CXX_FLAGS_INIT "${ABS_C2000_CPU_FLAGS} --include_path=${C2000_CGT_ROOT}/include")
set(CMAKE_ASM_FLAGS_INIT "${ABS_C2000_CPU_FLAGS}")
set(CMAKE_C_FLAGS_RELEASE_INIT "-O2 --opt_for_speed=2")
set(CMAKE_C_FLAGS_RELWITHDEBINFO_INIT "-O2 --opt_for_speed=2 -g")
set(CMAKE_C_FLAGS_DEBUG_INIT "-g")

# The compiler check links an executable, which needs a linker command file:
# check by building a static library instead.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(CMAKE_FIND_ROOT_PATH "${C2000_CGT_ROOT}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)

# Language standard and link rule after CMake's TI compiler module:
# relaxed ANSI C99 (strict ANSI would disable __interrupt, __cregister and the
# ramfunc attribute) and the map file through -m.
set(CMAKE_USER_MAKE_RULES_OVERRIDE "${CMAKE_CURRENT_LIST_DIR}/ti-c2000-rules.cmake")

# Firmware diagnostics for cl2000 (GCC's -W flags mean nothing to it):
# every warning is an error, numbers shown so a suppression can be precise.
set(ABS_FIRMWARE_C_FLAGS_OVERRIDE --emit_warnings_as_errors --display_error_number)
