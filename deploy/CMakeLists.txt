# Live control (README.md): so far the state estimator the bridge will run.
add_library(zimp_deploy_estimator src/state_estimator.cpp)
target_include_directories(zimp_deploy_estimator PUBLIC include)
target_link_libraries(zimp_deploy_estimator PUBLIC zimp_common zimp_lcmtypes)
zimp_defaults(zimp_deploy_estimator)
