# checks/: invariants on hand-built sessions, `zimp check` on hand-built logs, reports, campaigns.
zimp_add_test(checks_test SOURCES session_checker_test.cpp safe_decode_test.cpp LIBS zimp_checks LABELS asan)  # also run under the sanitizers by scripts/test
zimp_add_test(checks_cli_test SOURCES check_cli_test.cpp LIBS zimp_checks nlohmann_json::nlohmann_json LABELS checks)
target_compile_definitions(checks_cli_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>")
add_dependencies(checks_cli_test zimp)
