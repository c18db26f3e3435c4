# walk_60s_2kg_cd.yaml with the ARMPC (controller_armpc.yaml): the session whose solves
# controller/README.md "The ARMPC" times with `zimp analyze solvers`.
scenario:
  name: walk_60s_2kg_cd_armpc
  robot: ../aliengo.yaml
  arm: ../arm.yaml
  payload: 2.0
  regime: cd
  controller: ../controller_armpc.yaml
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
