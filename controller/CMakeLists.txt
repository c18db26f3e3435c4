# Gait, footholds and swing, the nominal SRBD MPC and its solvers, leg torque mapping, the safety
# supervisor, and the zimp-controller node (README.md). Never includes MuJoCo.
add_library(zimp_controller
  src/armpc_model.cpp
  src/body_state.cpp
  src/controller_params.cpp
  src/foothold_edges.cpp
  src/gait.cpp
  src/ipopt_solver.cpp
  src/leg_command.cpp
  src/messages.cpp
  src/mpc_problem.cpp
  src/node.cpp
  src/observer.cpp
  src/plan_message.cpp
  src/safety.cpp
  src/srbd_mpc.cpp
  src/solvers.cpp
  src/step.cpp
  src/structured_problem.cpp
  src/structured_residuals.cpp
  src/structured_riccati.cpp
  src/structured_solver.cpp
  src/swing.cpp
  src/terrain_map.cpp
  src/walk_contacts.cpp
  src/walk_control.cpp
  src/walk_footholds.cpp
  src/walk_horizon.cpp
  src/walk_legs.cpp
  src/walk_sway.cpp)
target_include_directories(zimp_controller PUBLIC include)
target_link_libraries(zimp_controller PUBLIC zimp_core zimp_lcmtypes PRIVATE PkgConfig::IPOPT ${OCTOMAP_LIBRARIES})
target_include_directories(zimp_controller SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
zimp_defaults(zimp_controller)

# Reading config files (the shell's side; step() does no I/O).
add_library(zimp_controller_config src/node_config.cpp)
target_link_libraries(zimp_controller_config PUBLIC zimp_controller zimp_common)
zimp_defaults(zimp_controller_config)

# The replay modes' shared part (--describe-io, the feed and output logs): both node binaries.
add_library(zimp_node_replay node_replay/replay_io.cpp)
target_include_directories(zimp_node_replay PUBLIC node_replay)
target_link_libraries(zimp_node_replay PUBLIC zimp_lcm_schema zimp_common nlohmann_json::nlohmann_json PkgConfig::LCM)
zimp_defaults(zimp_node_replay)

add_executable(zimp-controller node/main.cpp node/replay_mode.cpp)
target_link_libraries(zimp-controller PRIVATE zimp_controller_config zimp_node_replay CLI11::CLI11 PkgConfig::LCM)
zimp_defaults(zimp-controller)

# zimp-observer: the end-effector wrench observer's shell (src/observer.cpp is its step).
add_executable(zimp-observer observer_node/main.cpp observer_node/replay_mode.cpp)
target_link_libraries(zimp-observer PRIVATE zimp_controller_config zimp_node_replay CLI11::CLI11 PkgConfig::LCM)
zimp_defaults(zimp-observer)
