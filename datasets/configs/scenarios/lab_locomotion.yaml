# The lab's locomotion task (reference/aliengo.md "Their task set"): 2 kg, CD arm, back-diagonal
# crawl at duty 0.8; 0.1 m/s forward 2-14 s, turn in place at 0.2 rad/s 14-22 s, 0.1 m/s backward
# 22-30 s, stop (zero command: four feet down), 34 s. The nominal walks every segment:
# controller/README.md "The lab's tasks".
scenario:
  name: lab_locomotion
  robot: ../aliengo.yaml
  arm: ../arm.yaml
  payload: 2.0
  regime: cd
  controller: ../controller.yaml
  observer: ../observer.yaml
  gait: ../gait_back_diagonal_crawl_df08.yaml
  commands:
    - {start: 2.0, velocity: [0.1, 0.0, 0.0]}
    - {start: 14.0, velocity: [0.0, 0.0, 0.2]}
    - {start: 22.0, velocity: [-0.1, 0.0, 0.0]}
    - {start: 30.0, velocity: [0.0, 0.0, 0.0]}
  terrain: {type: flat}
  disturbances: []
  duration: 34.0
  timing: lockstep
  noise: {seed: 1}
checks:
  window_start_s: 2.0
