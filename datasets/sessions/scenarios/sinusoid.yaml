# Golden: walking as golden_walk under the 20 N 1 Hz sinusoid of Table I along x at the end-effector.
scenario:
  name: golden_sinusoid
  robot: ../../configs/aliengo.yaml
  arm: ../../configs/arm.yaml
  payload: 2.0
  regime: cd
  controller: ../../configs/controller.yaml
  observer: ../../configs/observer.yaml
  gait: ../../configs/gait_back_diagonal_crawl_df08.yaml
  forward_speed: 0.1
  walk_start: 0.5
  terrain: {type: flat}
  disturbances:
    - {type: sinusoid, start: 1.5, amplitude: 20.0, frequency: 1.0, duration: 2.5}
  duration: 4.0
  timing: lockstep
