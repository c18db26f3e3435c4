# recorder/: the log library (LCM log format, reader, writer, zstd, statistics and tools) and,
# apart from it, the recording engine; the `zimp record` / `zimp log ...` verbs (README.md).
# Reading logs (checks/, the harness in replay/) needs only zimp_log: no threads, no LCM bus.
add_library(zimp_log
  src/byte_stream.cpp
  src/log_reader.cpp
  src/log_stats.cpp
  src/log_tools.cpp
  src/log_writer.cpp
  src/zimp_message.cpp)
target_include_directories(zimp_log PUBLIC include)
target_link_libraries(zimp_log PUBLIC zimp_common zimp_lcmtypes zimp_lcm_schema nlohmann_json::nlohmann_json PRIVATE PkgConfig::ZSTD)
zimp_defaults(zimp_log)

# The recording engine: receive thread, bounded queue, writer thread, pieces, manifests.
add_library(zimp_recorder
  src/piece_finisher.cpp
  src/recorder.cpp
  src/session_event.cpp
  src/socket_drops.cpp)
target_link_libraries(zimp_recorder PUBLIC zimp_log Threads::Threads PkgConfig::LCM)
zimp_defaults(zimp_recorder)

add_library(zimp_recorder_verbs src/verbs.cpp src/verbs_log.cpp src/verbs_record.cpp src/verbs_export.cpp)
target_link_libraries(zimp_recorder_verbs PUBLIC zimp_recorder CLI11::CLI11)
zimp_defaults(zimp_recorder_verbs)

# Load generator for the recorder tests and benchmark (scripts/bench-recorder).
add_executable(zimp_lcm_loadgen tools/loadgen.cpp)
target_link_libraries(zimp_lcm_loadgen PRIVATE zimp_log PkgConfig::LCM CLI11::CLI11)
zimp_defaults(zimp_lcm_loadgen)

# GCC 12 reports a false -Wmaybe-uninitialized inside <regex> when built with the sanitizers.
set_source_files_properties(src/recorder.cpp src/verbs_log.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
