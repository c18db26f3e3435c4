# The zimp binary as a user runs it: exit codes, one-line errors, JSON contracts.
zimp_add_test(cli_analyze_test SOURCES analyze_cli_test.cpp LIBS nlohmann_json::nlohmann_json LABELS cli)
target_compile_definitions(cli_analyze_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>")
add_dependencies(cli_analyze_test zimp)

# Unknown keys in every YAML type, through the binaries (zimp, zimp-sim, zimp-controller).
zimp_add_test(cli_config_keys_test SOURCES config_keys_test.cpp LABELS cli)
target_compile_definitions(cli_config_keys_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>" ZIMP_SIM_BINARY="$<TARGET_FILE:zimp-sim>"
  ZIMP_CONTROLLER_BINARY="$<TARGET_FILE:zimp-controller>")
add_dependencies(cli_config_keys_test zimp zimp-sim zimp-controller zimp-observer)

# `zimp analyze solvers` over the log of a short walking session (zimp session, then the verb).
zimp_add_test(cli_analyze_solvers_test SOURCES analyze_solvers_test.cpp LIBS nlohmann_json::nlohmann_json LABELS cli)
target_compile_definitions(cli_analyze_solvers_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>")
add_dependencies(cli_analyze_solvers_test zimp zimp-sim zimp-controller zimp-observer)
