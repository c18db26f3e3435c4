# Paper Table I, impulse: 8 pulses of 30 N for 0.2 s along world x at the end-effector, 2 kg, CD.
scenario:
  name: impulse_2kg_cd
  robot: ../aliengo.yaml
  arm: ../arm.yaml
  payload: 2.0
  regime: cd
  controller: ../controller.yaml
  observer: ../observer.yaml
  gait: ../gait_back_diagonal_crawl_df08.yaml
  forward_speed: 0.1
  terrain: {type: flat}
  disturbances:
    - {type: impulse_train, start: 2.0, amplitude: 30.0, count: 8, pulse_width: 0.2, period: 2.0, direction: [1, 0, 0]}
  duration: 20.0
  timing: lockstep
  noise: {seed: 1, joint_position: 0.0, joint_velocity: 0.0, gyro: 0.0, accelerometer: 0.0}
