# The MuJoCo plant in-process (no processes for physics), scenarios, the node's step function,
# and the verbs as a user runs them.
zimp_add_test(sim_plant_test SOURCES plant_test.cpp LIBS zimp_sim LABELS sim)
