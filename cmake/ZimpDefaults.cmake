# Compile settings for the project's own targets (generated and third-party code is exempt).
option(ZIMP_WERROR "Treat warnings as errors in the project's own code" ON)
option(ZIMP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(ZIMP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# zimp_defaults(target): warnings (as errors) and the include root for one of our targets.
function(zimp_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
  if(ZIMP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# zimp_add_test(name SOURCES ... LIBS ...): one GoogleTest executable, discovered by ctest.
function(zimp_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  zimp_defaults(${name})
  target_compile_definitions(${name} PRIVATE ZIMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ZIMP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()
