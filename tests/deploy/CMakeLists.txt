# deploy/: the state estimator against the plant's truth, and its bad input.
zimp_add_test(deploy_estimator_test SOURCES state_estimator_test.cpp
  LIBS zimp_deploy_estimator zimp_sim zimp_controller_config LABELS deploy)
# The safety supervisor: each fault, each clamp, the soft start and the way down.
zimp_add_test(deploy_supervisor_test SOURCES supervisor_test.cpp LIBS zimp_deploy_supervisor LABELS deploy)
# The operator's terminal: its status line and the ZIMP_TELEOP of each key.
zimp_add_test(deploy_operator_console_test SOURCES operator_console_test.cpp LIBS zimp_deploy_operator LABELS deploy)
# Fault injection through zimp-bridge against zimp-sim in realtime, zimp-controller walking on the
# estimate (realtime: alone on the machine).
zimp_add_test(deploy_bridge_fault_test SOURCES bridge_fault_test.cpp LIBS zimp_lcmtypes zimp_lcm_schema
  nlohmann_json::nlohmann_json PkgConfig::LCM LABELS deploy SERIAL)
add_dependencies(deploy_bridge_fault_test zimp-bridge zimp-sim zimp-controller zimp)
target_compile_definitions(deploy_bridge_fault_test PRIVATE ZIMP_BINARY="$<TARGET_FILE:zimp>")
# The bridge's tick between the plant and the controller in one process, lockstep: each fault to the tick.
zimp_add_test(deploy_bridge_closed_loop_test SOURCES bridge_closed_loop_test.cpp
  LIBS zimp_deploy_bridge zimp_sim zimp_controller_config LABELS deploy)
# zimp-bridge's bad input through the binary: exit 2, one line naming the file and field.
zimp_add_test(deploy_bridge_cli_test SOURCES bridge_cli_test.cpp LIBS nlohmann_json::nlohmann_json LABELS deploy)
if(TARGET zimp_deploy_unitree)
  target_compile_definitions(deploy_bridge_cli_test PRIVATE ZIMP_HAVE_UNITREE_SDK=1)
endif()
add_dependencies(deploy_bridge_cli_test zimp-bridge zimp-sim)

# The promotion gate through `zimp promote` and `zimp live --dry-run` (one real promotion, ~12 s),
# and the record's library.
zimp_add_test(deploy_promotion_test SOURCES promotion_test.cpp LIBS zimp_deploy_promotion LABELS deploy)
add_dependencies(deploy_promotion_test zimp zimp-controller zimp-observer zimp-sim zimp-bridge)

# The Unitree link's mapping and config, on structs shaped as the SDK's (no SDK needed).
zimp_add_test(deploy_unitree_low_level_test SOURCES unitree_low_level_test.cpp LIBS zimp_deploy_bridge LABELS deploy)
