# checks/: invariants on hand-built sessions, `zimp check` on hand-built logs, reports, campaigns.
zimp_add_test(checks_test SOURCES session_checker_test.cpp LIBS zimp_checks LABELS asan)  # also run under the sanitizers by scripts/test
zimp_add_test(checks_cli_test SOURCES check_cli_test.cpp LIBS zimp_checks nlohmann_json::nlohmann_json LABELS checks)
target_compile_definitions(checks_cli_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>")
add_dependencies(checks_cli_test zimp)

# A stand-in for `zimp session` with known margins, for the campaign tests.
add_executable(checks_fake_session fake_session.cpp)
target_link_libraries(checks_fake_session PRIVATE zimp_checks yaml-cpp::yaml-cpp)
target_compile_definitions(checks_fake_session PRIVATE ZIMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
zimp_defaults(checks_fake_session)
zimp_add_test(checks_campaign_test SOURCES campaign_test.cpp LIBS zimp_checks nlohmann_json::nlohmann_json LABELS checks)
target_compile_definitions(checks_campaign_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>" FAKE_SESSION="$<TARGET_FILE:checks_fake_session>")
add_dependencies(checks_campaign_test zimp checks_fake_session)
zimp_add_test(checks_campaign_slurm_test SOURCES campaign_slurm_test.cpp LIBS nlohmann_json::nlohmann_json LABELS checks)
target_compile_definitions(checks_campaign_slurm_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>" FAKE_SESSION="$<TARGET_FILE:checks_fake_session>")
add_dependencies(checks_campaign_slurm_test zimp checks_fake_session)

# The Slurm backend on a real single-node Slurm (munge, slurmctld, slurmd started and stopped by
# checks/scripts/slurm-localhost) against the local backend, with real 3 s sessions: about 35 s.
add_test(NAME checks_slurm_localhost
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_localhost_test.sh $<TARGET_FILE:zimp> ${CMAKE_CURRENT_BINARY_DIR}/slurm_localhost)
set_tests_properties(checks_slurm_localhost PROPERTIES LABELS "checks;slurm" TIMEOUT 300)

# The observer's RMS error in Table I's scenarios (controller/README.md "The observer"): three
# 20 s sessions through `zimp campaign`, about 6 s on two cores.
zimp_add_test(checks_observer_table1_test SOURCES observer_table1_test.cpp LIBS nlohmann_json::nlohmann_json LABELS checks)
target_compile_definitions(checks_observer_table1_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>")
add_dependencies(checks_observer_table1_test zimp zimp-sim zimp-controller zimp-observer)

# The walking pull-release (checks/README.md): two 16 s sessions through `zimp campaign`.
zimp_add_test(checks_pull_release_test SOURCES pull_release_test.cpp LIBS nlohmann_json::nlohmann_json LABELS checks)
target_compile_definitions(checks_pull_release_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>")
add_dependencies(checks_pull_release_test zimp zimp-sim zimp-controller zimp-observer)

# The lab's task set (controller/README.md "The lab's tasks"): four sessions (110 s of sim), about 8 s.
zimp_add_test(checks_lab_tasks_test SOURCES lab_tasks_test.cpp LIBS nlohmann_json::nlohmann_json LABELS checks)
target_compile_definitions(checks_lab_tasks_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>")
add_dependencies(checks_lab_tasks_test zimp zimp-sim zimp-controller zimp-observer)

# `zimp analyze identify` on three 20 s walking sessions (UD, CD, OD): about 6 s.
zimp_add_test(checks_identify_test SOURCES identify_test.cpp LIBS zimp_core zimp_controller_config nlohmann_json::nlohmann_json LABELS checks)
target_compile_definitions(checks_identify_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>")
add_dependencies(checks_identify_test zimp zimp-sim zimp-controller zimp-observer)
