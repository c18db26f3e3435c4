# The zimp binary as a user runs it: exit codes, one-line errors, JSON contracts.
zimp_add_test(cli_analyze_test SOURCES analyze_cli_test.cpp LIBS nlohmann_json::nlohmann_json LABELS cli)
target_compile_definitions(cli_analyze_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>")
add_dependencies(cli_analyze_test zimp)
