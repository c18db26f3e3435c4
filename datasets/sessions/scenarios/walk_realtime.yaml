# Golden: golden_walk in realtime timing (the sim paced by the wall clock, the nodes as processes on the bus).
scenario:
  name: golden_walk_realtime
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
  duration: 4.0
  timing: realtime
