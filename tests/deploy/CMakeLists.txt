# deploy/: the state estimator against the plant's truth, and its bad input.
zimp_add_test(deploy_estimator_test SOURCES state_estimator_test.cpp
  LIBS zimp_deploy_estimator zimp_sim zimp_controller_config LABELS deploy)
