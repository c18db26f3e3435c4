# Controller unit tests: gait schedule, MPC rows, Ipopt solver, step (stand, safe mode, inputs).
zimp_add_test(controller_test
  SOURCES gait_test.cpp srbd_rows_test.cpp ipopt_solver_test.cpp structured_solver_test.cpp step_test.cpp config_test.cpp terrain_test.cpp
    static_arm_test.cpp observer_test.cpp armpc_test.cpp touchdown_test.cpp output_cost_test.cpp swing_test.cpp
  LIBS zimp_controller_config ${OCTOMAP_LIBRARIES} LABELS controller)
target_include_directories(controller_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})

# No heap allocation inside a structured solve: its own binary, which replaces malloc to count
# (not under the sanitizers, which replace it themselves).
zimp_add_test(controller_solver_memory_test SOURCES structured_alloc_test.cpp LIBS zimp_controller LABELS controller)

# The zimp-controller binary: --help, bad input, and one LCM round trip.
zimp_add_test(controller_node_test SOURCES node_test.cpp LIBS zimp_lcmtypes zimp_common LABELS controller)
target_compile_definitions(controller_node_test PRIVATE ZIMP_CONTROLLER="$<TARGET_FILE:zimp-controller>")
target_include_directories(controller_node_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(controller_node_test zimp-controller)

# The zimp-observer binary: --help, bad input, one LCM round trip a tick.
zimp_add_test(controller_observer_node_test SOURCES observer_node_test.cpp LIBS zimp_lcmtypes zimp_common LABELS controller)
target_compile_definitions(controller_observer_node_test PRIVATE ZIMP_OBSERVER="$<TARGET_FILE:zimp-observer>")
target_include_directories(controller_observer_node_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(controller_observer_node_test zimp-observer)

# Closed loop on the MuJoCo plant, in-process (tests may link sim/; controller/ never does).
if(TARGET zimp_sim)
  add_library(zimp_controller_closed_loop STATIC closed_loop.cpp mpc_capture.cpp)
  target_link_libraries(zimp_controller_closed_loop PUBLIC zimp_controller_config zimp_sim)
  zimp_defaults(zimp_controller_closed_loop)
  target_compile_definitions(zimp_controller_closed_loop PRIVATE ZIMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # The "Must show" experiment: controller_walk --gait ... --payload ... --duration 60 (README).
  add_executable(controller_walk walk_main.cpp)
  target_link_libraries(controller_walk PRIVATE zimp_controller_closed_loop CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(controller_walk PRIVATE ZIMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  zimp_defaults(controller_walk)

  zimp_add_test(controller_walk_test SOURCES walk_test.cpp solver_agreement_test.cpp LIBS zimp_controller_closed_loop
    LABELS controller)

  # The observer against the plant's truth (controller/README.md "The observer").
  zimp_add_test(controller_observer_plant_test SOURCES observer_plant_test.cpp LIBS zimp_controller_closed_loop
    LABELS controller)

  # The MPC beside the ticks: applied d ticks later, the same bits twice, faults with a solve in flight.
  zimp_add_test(controller_node_beside_test SOURCES node_beside_test.cpp LIBS zimp_controller_closed_loop
    LABELS controller)

  # The ARMPC's arm on a moving base against MuJoCo's dynamics of the plant (controller/README.md).
  zimp_add_test(controller_armpc_plant_test SOURCES armpc_plant_test.cpp LIBS zimp_controller_closed_loop
    LABELS controller)

  # The structured solver against Ipopt on problems of walking sessions (controller/README.md).
  add_executable(zimp_mpc_solver_bench mpc_solver_bench.cpp)
  target_link_libraries(zimp_mpc_solver_bench PRIVATE zimp_controller_closed_loop benchmark::benchmark)
  target_compile_definitions(zimp_mpc_solver_bench PRIVATE ZIMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  zimp_defaults(zimp_mpc_solver_bench)
endif()
