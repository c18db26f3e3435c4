# zimp-bridge (deploy/README.md): the robot it drives, the state estimator and the safety
# supervisor it runs. Paths are relative to this file.
bridge:
  robot: aliengo.yaml
  estimator: estimator.yaml
  supervisor: supervisor.yaml
