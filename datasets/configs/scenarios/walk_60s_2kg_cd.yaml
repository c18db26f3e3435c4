# 60 s of the back-diagonal crawl (0.5 Hz, duty factor 0.8) at 0.1 m/s with the CD arm and 2 kg on
# flat ground, lockstep: the session whose speed replay/README.md "zimp session" reports.
scenario:
  name: walk_60s_2kg_cd
  robot: ../aliengo.yaml
  arm: ../arm.yaml
  payload: 2.0
  regime: cd
  controller: ../controller.yaml
  observer: ../observer.yaml
  gait: ../gait_back_diagonal_crawl_df08.yaml
  forward_speed: 0.1
  walk_start: 1.0
  terrain: {type: flat}
  disturbances: []
  duration: 60.0
  timing: lockstep
  noise: {seed: 1}
checks:
  window_start_s: 3.0
