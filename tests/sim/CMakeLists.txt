# The MuJoCo plant in-process (no processes for physics), scenarios, the node's step function,
# and the verbs as a user runs them.
zimp_add_test(sim_plant_test SOURCES plant_test.cpp tf_validation_test.cpp LIBS zimp_sim LABELS sim)
zimp_add_test(sim_scenario_test SOURCES scenario_test.cpp ee_reference_test.cpp LIBS zimp_sim ${OCTOMAP_LIBRARIES} LABELS sim)
target_include_directories(sim_scenario_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
zimp_add_test(sim_node_test SOURCES sim_node_test.cpp LIBS zimp_sim LABELS sim)
zimp_add_test(sim_cli_test SOURCES sim_cli_test.cpp LIBS zimp_common zimp_lcmtypes nlohmann_json::nlohmann_json LABELS sim)
target_compile_definitions(sim_cli_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>" ZIMP_SIM_BINARY="$<TARGET_FILE:zimp-sim>")
add_dependencies(sim_cli_test zimp zimp-sim zimp-controller)
