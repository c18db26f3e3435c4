# The lab's rough-terrain task (reference/aliengo.md "Their task set"): 2 kg, CD arm,
# back-diagonal crawl at duty 0.8, 0.1 m/s forward 2-36 s over tilted blocks up to 0.1 m high
# (sim/README.md "Scenario": square blocks of 0.3 m, each at a random height and tilt from the
# seed; flat within 0.35 m of the start, under the standing feet), 40 s.
scenario:
  name: lab_rough_terrain
  robot: ../aliengo.yaml
  arm: ../arm.yaml
  payload: 2.0
  regime: cd
  controller: ../controller.yaml
  observer: ../observer.yaml
  gait: ../gait_back_diagonal_crawl_df08.yaml
  commands:
    - {start: 2.0, velocity: [0.1, 0.0, 0.0]}
    - {start: 36.0, velocity: [0.0, 0.0, 0.0]}
  terrain: {type: blocks, seed: 1, block_size: 0.3, block_height: 0.1, block_tilt_deg: 10, flat_radius: 0.35}
  disturbances: []
  duration: 40.0
  timing: lockstep
  noise: {seed: 1}
checks:
  window_start_s: 2.0
