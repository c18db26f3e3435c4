# The MuJoCo plant (model from the configs, stepping, terrain, disturbances, scenarios), the
# zimp-sim node and the `zimp session` / `zimp analyze tf-validate` verbs.
add_library(zimp_sim
  src/model.cpp
  src/plant.cpp
  src/standing_pd.cpp
  src/disturbance.cpp
  src/scenario.cpp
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

add_library(zimp_sim_verbs src/verb_tf_validate.cpp src/verb_session.cpp src/session.cpp)
target_link_libraries(zimp_sim_verbs PUBLIC zimp_sim zimp_recorder CLI11::CLI11 PkgConfig::LCM)
# Where `zimp session` finds the node binaries in the build tree (ZIMP_SIM_BIN /
# ZIMP_CONTROLLER_BIN override, PATH otherwise) and what it writes into ZIMP_SESSION.builds.
execute_process(COMMAND git rev-parse HEAD WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  OUTPUT_VARIABLE ZIMP_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ZIMP_GIT_COMMIT)
  set(ZIMP_GIT_COMMIT unknown)
endif()
target_compile_definitions(zimp_sim_verbs PRIVATE ZIMP_SIM_BINARY="$<TARGET_FILE:zimp-sim>"
  ZIMP_GIT_COMMIT="${ZIMP_GIT_COMMIT}" ZIMP_PROJECT_VERSION="${PROJECT_VERSION}")
if(TARGET zimp-controller)
  target_compile_definitions(zimp_sim_verbs PRIVATE ZIMP_CONTROLLER_BINARY="$<TARGET_FILE:zimp-controller>")
endif()
zimp_defaults(zimp_sim_verbs)

add_executable(zimp-sim apps/zimp_sim_main.cpp)
target_link_libraries(zimp-sim PRIVATE zimp_sim zimp_lcm_schema CLI11::CLI11 PkgConfig::LCM)
zimp_defaults(zimp-sim)
