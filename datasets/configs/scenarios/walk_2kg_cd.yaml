# Walk the back-diagonal crawl (0.5 Hz, duty factor 0.8, the lab's) at 0.1 m/s with the CD arm and 2 kg on
# flat ground for 20 s: Table I's flat case, and the base scenario the campaigns vary (a campaign's
# set: and axis keys must name keys that are here, so every key a campaign varies is written out).
scenario:
  name: walk_2kg_cd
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
  duration: 20.0
  timing: lockstep
  noise: {seed: 1}
checks:
  window_start_s: 3.0   # after the stand-up and the start of walking
