# recorder/: the LCM log format (reader, writer, zstd), log statistics and tools, the recording
# engine, and the `zimp record` / `zimp log ...` verbs.
find_package(OpenSSL REQUIRED)

add_library(zimp_recorder
  src/byte_stream.cpp
  src/log_reader.cpp
  src/log_stats.cpp
  src/log_tools.cpp
  src/log_writer.cpp
  src/piece_finisher.cpp
  src/recorder.cpp
  src/session_event.cpp
  src/sha256.cpp
  src/socket_drops.cpp
  src/zimp_message.cpp)
target_include_directories(zimp_recorder PUBLIC include)
target_link_libraries(zimp_recorder
  PUBLIC zimp_lcmtypes zimp_lcm_schema nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE PkgConfig::ZSTD OpenSSL::Crypto)
zimp_defaults(zimp_recorder)
# The build the ZIMP_SESSION event names (commit as of the last configure).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  OUTPUT_VARIABLE ZIMP_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ZIMP_GIT_COMMIT)
  set(ZIMP_GIT_COMMIT unknown)
endif()
set_source_files_properties(src/session_event.cpp PROPERTIES COMPILE_DEFINITIONS
  "ZIMP_VERSION=\"${PROJECT_VERSION}\";ZIMP_GIT_COMMIT=\"${ZIMP_GIT_COMMIT}\"")

add_library(zimp_recorder_verbs src/verbs.cpp src/verbs_log.cpp src/verbs_record.cpp src/verbs_export.cpp)
target_link_libraries(zimp_recorder_verbs PUBLIC zimp_cli_support zimp_recorder)
zimp_defaults(zimp_recorder_verbs)

# Load generator for the recorder tests and benchmark (scripts/bench-recorder).
add_executable(zimp_lcm_loadgen tools/loadgen.cpp)
target_link_libraries(zimp_lcm_loadgen PRIVATE zimp_recorder CLI11::CLI11)
zimp_defaults(zimp_lcm_loadgen)

# GCC 12 reports a false -Wmaybe-uninitialized inside <regex> when built with the sanitizers.
set_source_files_properties(src/recorder.cpp src/verbs_log.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
