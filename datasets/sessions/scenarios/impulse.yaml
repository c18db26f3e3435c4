# Golden: walking as golden_walk with two 30 N, 0.2 s pulses along x at the end-effector.
scenario:
  name: golden_impulse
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
    - {type: impulse_train, start: 2.0, amplitude: 30.0, count: 2, pulse_width: 0.2, period: 1.0, direction: [1, 0, 0]}
  duration: 4.0
  timing: lockstep
