# Live control (README.md): the state estimator and the safety supervisor the bridge runs.
add_library(zimp_deploy_estimator src/state_estimator.cpp)
target_include_directories(zimp_deploy_estimator PUBLIC include)
target_link_libraries(zimp_deploy_estimator PUBLIC zimp_common zimp_lcmtypes)
zimp_defaults(zimp_deploy_estimator)

add_library(zimp_deploy_supervisor src/supervisor.cpp)
target_include_directories(zimp_deploy_supervisor PUBLIC include)
target_link_libraries(zimp_deploy_supervisor PUBLIC zimp_common zimp_lcmtypes)
zimp_defaults(zimp_deploy_supervisor)

# One bridge tick (estimator and supervisor) and the robot links; the zimp-bridge shell.
add_library(zimp_deploy_bridge src/bridge.cpp src/sim_link.cpp)
target_include_directories(zimp_deploy_bridge PUBLIC include)
target_link_libraries(zimp_deploy_bridge PUBLIC zimp_deploy_estimator zimp_deploy_supervisor zimp_common zimp_lcmtypes
  zimp_lcm_schema PkgConfig::LCM)
zimp_defaults(zimp_deploy_bridge)

add_executable(zimp-bridge apps/zimp_bridge_main.cpp)
target_link_libraries(zimp-bridge PRIVATE zimp_deploy_bridge zimp_replay CLI11::CLI11)
zimp_defaults(zimp-bridge)
if(TARGET zimp-sim)
  add_dependencies(zimp-bridge zimp-sim)  # the sim link starts it
endif()
