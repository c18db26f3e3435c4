cmake_minimum_required(VERSION 3.22)
project(zimp VERSION 0.1.0 LANGUAGES C CXX)

# One library target per folder; the `zimp` tool and the nodes are thin shells over them.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(ZimpDefaults)
include(ZimpDependencies)
include(ZimpLinkRules)

enable_testing()

add_subdirectory(lcmtypes)
add_subdirectory(core)
add_subdirectory(common)
# Folders that later issues fill; each is added as soon as it has a CMakeLists.txt.
foreach(part controller sim recorder replay checks deploy)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    add_subdirectory(${part})
  endif()
endforeach()
add_subdirectory(cli)
add_subdirectory(tests)

# The layout's link rules: a folder links only what DESIGN.md's table lets it (a configure error otherwise).
zimp_check_link_rules(ROOT "${PROJECT_SOURCE_DIR}")
