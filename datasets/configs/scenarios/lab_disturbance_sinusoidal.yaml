# The lab's sinusoidal-disturbance task (reference/aliengo.md "Their task set"): 2 kg, CD arm,
# back-diagonal crawl at duty 0.8, 0.1 m/s from 1 s; (15 sin 2 pi t, 0, 0) N at the end-effector
# from 1 s (the paper's text says 20 N: Table I's sinusoid is that one); 20 s.
scenario:
  name: lab_disturbance_sinusoidal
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
    - {type: sinusoid, start: 1.0, amplitude: 15.0, frequency: 1.0, duration: 19.0, direction: [1, 0, 0]}
  duration: 20.0
  timing: lockstep
  noise: {seed: 1}
checks:
  window_start_s: 2.0
