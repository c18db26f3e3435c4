# replay/: the harness and `zimp session` as a user runs them, faults included.
zimp_add_test(replay_session_test SOURCES session_test.cpp LIBS zimp_log zimp_common nlohmann_json::nlohmann_json PkgConfig::LCM LABELS replay)
target_compile_definitions(replay_session_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>" ZIMP_SIM_BINARY="$<TARGET_FILE:zimp-sim>")
add_dependencies(replay_session_test zimp zimp-sim zimp-controller zimp-observer)

zimp_add_test(replay_session_fault_test SOURCES session_fault_test.cpp LIBS zimp_log zimp_common nlohmann_json::nlohmann_json PkgConfig::LCM LABELS replay)
target_compile_definitions(replay_session_fault_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>")
add_dependencies(replay_session_fault_test zimp zimp-sim zimp-controller zimp-observer)

# zimp and both nodes under ASan + UBSan (label asan: scripts/test runs it in the asan preset).
zimp_add_test(replay_session_sanitized_test SOURCES session_sanitized_test.cpp LIBS nlohmann_json::nlohmann_json LABELS asan)
target_compile_definitions(replay_session_sanitized_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>")
add_dependencies(replay_session_sanitized_test zimp zimp-sim zimp-controller zimp-observer)

# `zimp replay` over the golden sessions (datasets/sessions/), --config, --update, bad input.
zimp_add_test(replay_replay_test SOURCES replay_test.cpp LIBS zimp_log zimp_lcm_schema zimp_common nlohmann_json::nlohmann_json PkgConfig::LCM LABELS replay)
target_compile_definitions(replay_replay_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>" ZIMP_OBSERVER="$<TARGET_FILE:zimp-observer>")
add_dependencies(replay_replay_test zimp zimp-sim zimp-controller zimp-observer)
# The golden suite as scripts/test runs it: every golden through every known node, bit for bit.
add_test(NAME replay_golden_suite COMMAND zimp replay --suite ${PROJECT_SOURCE_DIR}/datasets/sessions
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(replay_golden_suite PROPERTIES LABELS replay)

# The harness's start-up handshake: `ready` on a node's stdout, and a node that never says it.
zimp_add_test(replay_harness_test SOURCES harness_test.cpp LIBS zimp_replay LABELS replay)

# Recorded against replayed outputs field by field (compare.hpp): bits, rules, variable-length arrays.
zimp_add_test(replay_compare_test SOURCES compare_test.cpp LIBS zimp_replay LABELS replay)

# Message headers read off the wire through the schema (replay/src/wire.hpp) against the generated decode.
zimp_add_test(replay_wire_test SOURCES wire_test.cpp LIBS zimp_replay LABELS replay)
target_include_directories(replay_wire_test PRIVATE ${PROJECT_SOURCE_DIR}/replay/src)
