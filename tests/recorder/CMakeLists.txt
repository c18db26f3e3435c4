# recorder/: log format, tools, the recording engine and the zimp record / zimp log verbs.
zimp_add_test(recorder_log_test SOURCES log_io_test.cpp LIBS zimp_log LABELS recorder)
# Damaged logs; labelled asan so that scripts/test also runs them under the sanitizers.
zimp_add_test(recorder_corruption_test SOURCES corruption_test.cpp LIBS zimp_log LABELS asan)
zimp_add_test(recorder_log_cli_test SOURCES log_cli_test.cpp LIBS zimp_log nlohmann_json::nlohmann_json LABELS recorder)
target_compile_definitions(recorder_log_cli_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>")
add_dependencies(recorder_log_cli_test zimp)
zimp_add_test(recorder_test SOURCES recorder_test.cpp LIBS zimp_recorder zimp_common nlohmann_json::nlohmann_json LABELS recorder SERIAL)
target_compile_definitions(recorder_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>" ZIMP_LOADGEN="$<TARGET_FILE:zimp_lcm_loadgen>")
add_dependencies(recorder_test zimp zimp_lcm_loadgen)
zimp_add_test(recorder_export_test SOURCES export_test.cpp LIBS zimp_log LABELS recorder)
target_compile_definitions(recorder_export_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>")
add_dependencies(recorder_export_test zimp)
