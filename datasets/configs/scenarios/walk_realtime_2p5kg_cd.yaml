# Walk 60 s in realtime timing (each node on its own clock, as on the robot): the back-diagonal
# crawl (0.5 Hz, duty factor 0.8) at 0.1 m/s with the CD arm and 2.5 kg on flat ground. The
# controller's MPC runs inside its 500 Hz tick, so its solve must fit between two states
# (the stale-state check is 20 ms): replay/README.md "zimp session" has the result.
scenario:
  name: walk_realtime_2p5kg_cd
  robot: ../aliengo.yaml
  arm: ../arm.yaml
  payload: 2.5
  regime: cd
  controller: ../controller.yaml
  observer: ../observer.yaml
  gait: ../gait_back_diagonal_crawl_df08.yaml
  forward_speed: 0.1
  walk_start: 1.0
  terrain: {type: flat}
  disturbances: []
  duration: 60.0
  timing: realtime
  noise: {seed: 1}
checks:
  window_start_s: 3.0
