# Golden: the back-diagonal crawl at 0.1 m/s, 2 kg CD, flat ground: autostart at 0.5 s, lift-offs from 1.5 s.
scenario:
  name: golden_walk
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
  timing: lockstep
  noise: {seed: 1}
