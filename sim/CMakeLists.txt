# The MuJoCo plant (model from the configs, stepping, terrain, disturbances, scenarios), the
# zimp-sim node and the `zimp session` / `zimp analyze tf-validate` verbs.
add_library(zimp_sim
  src/model.cpp
  src/plant.cpp
  src/standing_pd.cpp
  src/disturbance.cpp
  src/scenario.cpp
  src/tf_validation.cpp
  src/terrain.cpp)
target_include_directories(zimp_sim PUBLIC include)
target_include_directories(zimp_sim SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(zimp_sim PUBLIC zimp_core mujoco::mujoco PRIVATE ${OCTOMAP_LIBRARIES})
zimp_defaults(zimp_sim)

add_executable(sim_benchmark bench/plant_benchmark.cpp)
target_link_libraries(sim_benchmark PRIVATE zimp_sim benchmark::benchmark)
target_compile_definitions(sim_benchmark PRIVATE ZIMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
zimp_defaults(sim_benchmark)

add_library(zimp_sim_verbs src/verb_tf_validate.cpp src/verb_session.cpp)
target_link_libraries(zimp_sim_verbs PUBLIC zimp_cli_support zimp_sim)
zimp_defaults(zimp_sim_verbs)
