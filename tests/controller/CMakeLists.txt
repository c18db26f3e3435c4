# Controller unit tests: gait schedule, MPC rows, Ipopt solver, step (stand, safe mode, inputs).
zimp_add_test(controller_test
  SOURCES gait_test.cpp srbd_rows_test.cpp ipopt_solver_test.cpp step_test.cpp config_test.cpp
  LIBS zimp_controller_config LABELS controller)

# The zimp-controller binary: --help, bad input, and one LCM round trip.
zimp_add_test(controller_node_test SOURCES node_test.cpp LIBS zimp_lcmtypes LABELS controller)
target_compile_definitions(controller_node_test PRIVATE ZIMP_CONTROLLER="$<TARGET_FILE:zimp-controller>")
target_include_directories(controller_node_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(controller_node_test zimp-controller)
