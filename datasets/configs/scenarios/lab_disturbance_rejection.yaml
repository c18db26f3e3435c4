# The lab's disturbance-rejection task (reference/aliengo.md "Their task set"): 2 kg, CD arm,
# back-diagonal crawl at duty 0.8, 0.1 m/s from 1 s; 8 end-effector pulses of 0.2 s at
# 3 + 2.2 k s of (30 cos a, 30 sin a, -10) N, a = -45 + 11.25 k degrees (31.6 N each, the
# direction written out); 24 s.
scenario:
  name: lab_disturbance_rejection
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
    - {type: impulse_train, start: 3.0, amplitude: 31.623, count: 1, pulse_width: 0.2, direction: [21.2132, -21.2132, -10]}
    - {type: impulse_train, start: 5.2, amplitude: 31.623, count: 1, pulse_width: 0.2, direction: [24.9441, -16.6671, -10]}
    - {type: impulse_train, start: 7.4, amplitude: 31.623, count: 1, pulse_width: 0.2, direction: [27.7164, -11.4805, -10]}
    - {type: impulse_train, start: 9.6, amplitude: 31.623, count: 1, pulse_width: 0.2, direction: [29.4236, -5.8527, -10]}
    - {type: impulse_train, start: 11.8, amplitude: 31.623, count: 1, pulse_width: 0.2, direction: [30.0000, 0.0000, -10]}
    - {type: impulse_train, start: 14.0, amplitude: 31.623, count: 1, pulse_width: 0.2, direction: [29.4236, 5.8527, -10]}
    - {type: impulse_train, start: 16.2, amplitude: 31.623, count: 1, pulse_width: 0.2, direction: [27.7164, 11.4805, -10]}
    - {type: impulse_train, start: 18.4, amplitude: 31.623, count: 1, pulse_width: 0.2, direction: [24.9441, 16.6671, -10]}
  duration: 24.0
  timing: lockstep
  noise: {seed: 1}
checks:
  window_start_s: 2.0
