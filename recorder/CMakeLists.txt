# recorder/: the LCM log format (reader, writer, zstd), log statistics and tools, the recording
# engine, and the `zimp record` / `zimp log ...` verbs.
find_package(OpenSSL REQUIRED)

add_library(zimp_recorder
  src/byte_stream.cpp
  src/log_reader.cpp
  src/log_stats.cpp
  src/log_tools.cpp
  src/log_writer.cpp
  src/sha256.cpp
  src/zimp_message.cpp)
target_include_directories(zimp_recorder PUBLIC include)
target_link_libraries(zimp_recorder
  PUBLIC zimp_lcmtypes nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE PkgConfig::ZSTD OpenSSL::Crypto)
zimp_defaults(zimp_recorder)

add_library(zimp_recorder_verbs src/verbs.cpp src/verbs_log.cpp)
target_link_libraries(zimp_recorder_verbs PUBLIC zimp_cli_support zimp_recorder)
zimp_defaults(zimp_recorder_verbs)
