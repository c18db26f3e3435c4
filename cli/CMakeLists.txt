# cli/: the top of the tree. The `zimp` dispatcher (each part's verbs register themselves, see
# src/main.cpp) and the `analyze` verbs that are pure analysis over core/. Nothing links cli/
# (cmake/ZimpLinkRules.cmake fails the configure if something does).
add_library(zimp_analyze src/analyze_arm.cpp src/analyze_zmp.cpp)
target_include_directories(zimp_analyze PUBLIC include)
target_link_libraries(zimp_analyze PUBLIC zimp_common CLI11::CLI11)
zimp_defaults(zimp_analyze)

# `zimp analyze solvers`: the controller's step over a log's recorded inputs, both MPC solvers.
add_library(zimp_analyze_solvers src/analyze_solvers.cpp)
target_include_directories(zimp_analyze_solvers PUBLIC include)
target_link_libraries(zimp_analyze_solvers PUBLIC zimp_common CLI11::CLI11 PRIVATE zimp_controller_config zimp_log
  zimp_lcm_schema yaml-cpp::yaml-cpp)
zimp_defaults(zimp_analyze_solvers)

# Lockstep `zimp session` in one process: the sim and controller nodes' step functions.
add_library(zimp_session_in_process src/session_in_process.cpp)
target_include_directories(zimp_session_in_process PUBLIC include)
target_link_libraries(zimp_session_in_process PUBLIC zimp_replay PRIVATE zimp_sim zimp_controller_config zimp_recorder)
zimp_defaults(zimp_session_in_process)

add_executable(zimp src/main.cpp)
target_link_libraries(zimp PRIVATE zimp_analyze zimp_analyze_solvers zimp_session_in_process)
# Verb libraries of the other parts (each defines zimp/<part>/verbs.hpp; see src/main.cpp).
foreach(part recorder sim checks replay deploy)
  if(TARGET zimp_${part}_verbs)
    target_link_libraries(zimp PRIVATE zimp_${part}_verbs)
  endif()
endforeach()
zimp_defaults(zimp)
