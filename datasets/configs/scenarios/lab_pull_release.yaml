# The lab's pull-release task (reference/aliengo.md "Their task set"): 2 kg, CD arm, standing;
# (15, +-10, -5) N at the end-effector (18.7 N) during 5-6.5, 10-12, 14-15.5 and 17-19 s, the
# y sign alternating (each ramped in over 0.1 s, then released at once); 26 s.
scenario:
  name: lab_pull_release
  robot: ../aliengo.yaml
  arm: ../arm.yaml
  payload: 2.0
  regime: cd
  controller: ../controller.yaml
  observer: ../observer.yaml
  gait: ../gait_back_diagonal_crawl_df08.yaml
  terrain: {type: flat}
  disturbances:
    - {type: pull_release, start: 5.0, amplitude: 18.708, ramp: 0.1, hold: 1.4, direction: [15, 10, -5]}
    - {type: pull_release, start: 10.0, amplitude: 18.708, ramp: 0.1, hold: 1.9, direction: [15, -10, -5]}
    - {type: pull_release, start: 14.0, amplitude: 18.708, ramp: 0.1, hold: 1.4, direction: [15, 10, -5]}
    - {type: pull_release, start: 17.0, amplitude: 18.708, ramp: 0.1, hold: 1.9, direction: [15, -10, -5]}
  duration: 26.0
  timing: lockstep
  noise: {seed: 1}
checks:
  window_start_s: 2.0
