# checks/: invariants over session logs, verdicts, reports, campaigns, catalog (README.md).
find_package(SQLite3 REQUIRED)
add_library(zimp_checks
  src/arm_identify.cpp
  src/campaign_aggregate.cpp
  src/campaign_file.cpp
  src/campaign_runner.cpp
  src/campaign_slurm.cpp
  src/catalog.cpp
  src/log_check.cpp
  src/log_events.cpp
  src/log_spectrum.cpp
  src/report.cpp
  src/scenario_params.cpp
  src/session_checker.cpp
  src/system_model.cpp
  src/thresholds.cpp
  src/verdict.cpp)
target_include_directories(zimp_checks PUBLIC include)
target_link_libraries(zimp_checks PUBLIC zimp_core zimp_common zimp_lcmtypes zimp_lcm_schema zimp_log PRIVATE yaml-cpp::yaml-cpp Threads::Threads SQLite::SQLite3)
zimp_defaults(zimp_checks)

add_library(zimp_checks_verbs src/verbs.cpp src/verb_campaign.cpp src/verb_campaign_slurm.cpp src/verb_catalog.cpp src/verb_check.cpp src/verb_fft.cpp src/verb_identify.cpp)
target_link_libraries(zimp_checks_verbs PUBLIC zimp_checks CLI11::CLI11)
zimp_defaults(zimp_checks_verbs)

# Check speed (target: 100 MB of log per second).
add_executable(check_benchmark bench/check_benchmark.cpp)
target_link_libraries(check_benchmark PRIVATE zimp_checks benchmark::benchmark)
target_compile_definitions(check_benchmark PRIVATE ZIMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
zimp_defaults(check_benchmark)
