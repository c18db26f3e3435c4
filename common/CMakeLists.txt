# common/: what every part shares and nothing else (README.md). No CLI11 here: options belong to
# the binaries and verbs.
find_package(OpenSSL REQUIRED)

add_library(zimp_common
  src/build_id.cpp
  src/config_files.cpp
  src/error.cpp
  src/figures.cpp
  src/files.cpp
  src/json.cpp
  src/lcm_url.cpp
  src/node_ready.cpp
  src/process.cpp
  src/sha256.cpp
  src/stop_signals.cpp)
target_include_directories(zimp_common PUBLIC include)
target_link_libraries(zimp_common PUBLIC zimp_core nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto yaml-cpp::yaml-cpp)
zimp_defaults(zimp_common)

# The build the ZIMP_SESSION event names: the commit as of the last configure.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  OUTPUT_VARIABLE ZIMP_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ZIMP_GIT_COMMIT)
  set(ZIMP_GIT_COMMIT unknown)
endif()
set_source_files_properties(src/build_id.cpp PROPERTIES COMPILE_DEFINITIONS
  "ZIMP_PROJECT_VERSION=\"${PROJECT_VERSION}\";ZIMP_GIT_COMMIT=\"${ZIMP_GIT_COMMIT}\";ZIMP_FLOAT_FLAGS=\"${ZIMP_FLOAT_FLAGS}\"")
