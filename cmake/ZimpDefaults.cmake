# Compile settings for the project's own targets (generated and third-party code is exempt).
option(ZIMP_WERROR "Treat warnings as errors in the project's own code" ON)
option(ZIMP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(ZIMP_EXTRA_COMPILE_OPTIONS "")
if(ZIMP_SANITIZE)
  set(ZIMP_EXTRA_COMPILE_OPTIONS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_compile_options(${ZIMP_EXTRA_COMPILE_OPTIONS})
  add_link_options(-fsanitize=address,undefined)
endif()

# The compiler and the flags that decide floating-point results (optimisation, -f and -m), for
# the builds ZIMP_SESSION lists: a replay on a build that differs here may differ in the last bits.
string(TOUPPER "${CMAKE_BUILD_TYPE}" zimp_build_type)
separate_arguments(zimp_flags UNIX_COMMAND "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${zimp_build_type}} ${ZIMP_EXTRA_COMPILE_OPTIONS}")
list(FILTER zimp_flags INCLUDE REGEX "^-(O|f|m)")
list(JOIN zimp_flags " " zimp_flags)
set(ZIMP_FLOAT_FLAGS "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_SYSTEM_PROCESSOR} ${zimp_flags}")
string(STRIP "${ZIMP_FLOAT_FLAGS}" ZIMP_FLOAT_FLAGS)

# zimp_defaults(target): warnings (as errors) and the include root for one of our targets.
function(zimp_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
  if(ZIMP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# Tests labelled `asan` are also built and run under the sanitizer preset by scripts/test; this
# target builds just them, so the sanitizer build stays small.
if(NOT TARGET zimp_asan_tests)
  add_custom_target(zimp_asan_tests)
endif()

# zimp_add_test(name SOURCES ... LIBS ... [LABELS ...] [SERIAL]): one GoogleTest executable,
# discovered by ctest. SERIAL: its tests never share the machine with other tests (load-sensitive,
# e.g. a recorder keeping up with 20,000 messages per second).
function(zimp_add_test name)
  cmake_parse_arguments(ARG "SERIAL" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  # zimp_common: tests/cli/run_command.hpp runs command lines through its process runner.
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} zimp_common GTest::gtest GTest::gtest_main GTest::gmock)
  zimp_defaults(${name})
  target_compile_definitions(${name} PRIVATE ZIMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ZIMP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(serial FALSE)
  if(ARG_SERIAL)
    set(serial TRUE)
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    PROPERTIES LABELS "${ARG_LABELS}" RUN_SERIAL ${serial} DISCOVERY_TIMEOUT 60)
  if("asan" IN_LIST ARG_LABELS)
    add_dependencies(zimp_asan_tests ${name})
  endif()
endfunction()
