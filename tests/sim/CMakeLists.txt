# The MuJoCo plant in-process (no processes for physics), scenarios, the node's step function,
# and the verbs as a user runs them.
zimp_add_test(sim_plant_test SOURCES plant_test.cpp tf_validation_test.cpp LIBS zimp_sim LABELS sim)
zimp_add_test(sim_scenario_test SOURCES scenario_test.cpp LIBS zimp_sim ${OCTOMAP_LIBRARIES} LABELS sim)
target_include_directories(sim_scenario_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
