# Loaded by ti-c2000.cmake through CMAKE_USER_MAKE_RULES_OVERRIDE, after
# CMake's Compiler/TI-C.cmake, so these replace its defaults.
set(CMAKE_C99_STANDARD_COMPILE_OPTION  "--c99")
set(CMAKE_C99_EXTENSION_COMPILE_OPTION "--c99" "--relaxed_ansi")
set(CMAKE_C_LINK_EXECUTABLE
    "<CMAKE_C_COMPILER> <FLAGS> --run_linker --output_file=<TARGET> -m=<TARGET_NAME>.map <CMAKE_C_LINK_FLAGS> <LINK_FLAGS> <OBJECTS> <LINK_LIBRARIES>")
