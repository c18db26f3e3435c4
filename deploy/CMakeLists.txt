# Live control (README.md): the state estimator and the safety supervisor the bridge runs.
add_library(zimp_deploy_estimator src/state_estimator.cpp)
target_include_directories(zimp_deploy_estimator PUBLIC include)
target_link_libraries(zimp_deploy_estimator PUBLIC zimp_common zimp_lcmtypes)
zimp_defaults(zimp_deploy_estimator)

add_library(zimp_deploy_supervisor src/supervisor.cpp)
target_include_directories(zimp_deploy_supervisor PUBLIC include)
target_link_libraries(zimp_deploy_supervisor PUBLIC zimp_common zimp_lcmtypes)
zimp_defaults(zimp_deploy_supervisor)

