# The MuJoCo plant (model from the configs, stepping, terrain, disturbances, scenarios), the
# zimp-sim node and the `zimp analyze tf-validate` verb. No recorder, no harness: `zimp session`
# (replay/) runs zimp-sim as a process.
add_library(zimp_sim
  src/model.cpp
  src/plant.cpp
  src/standing_pd.cpp
  src/disturbance.cpp
  src/scenario.cpp
  src/ee_reference.cpp
  src/tf_validation.cpp
  src/sim_node.cpp
  src/terrain.cpp)
target_include_directories(zimp_sim PUBLIC include)
target_include_directories(zimp_sim SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(zimp_sim PUBLIC zimp_common zimp_lcmtypes mujoco::mujoco PRIVATE ${OCTOMAP_LIBRARIES})
zimp_defaults(zimp_sim)

add_executable(sim_benchmark bench/plant_benchmark.cpp)
target_link_libraries(sim_benchmark PRIVATE zimp_sim benchmark::benchmark)
target_compile_definitions(sim_benchmark PRIVATE ZIMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
zimp_defaults(sim_benchmark)

# `zimp analyze tf-validate`: the plant's transfer-function experiment as a verb.
add_library(zimp_sim_verbs src/verb_tf_validate.cpp)
target_link_libraries(zimp_sim_verbs PUBLIC zimp_sim CLI11::CLI11)
zimp_defaults(zimp_sim_verbs)

add_executable(zimp-sim apps/zimp_sim_main.cpp)
target_link_libraries(zimp-sim PRIVATE zimp_sim zimp_lcm_schema CLI11::CLI11 PkgConfig::LCM)
zimp_defaults(zimp-sim)
