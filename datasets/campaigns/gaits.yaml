# Paper Fig. 5c-d: base-acceleration spectra of the back-diagonal and circular crawls (0.5 Hz,
# duty factor 0.7), CD arm with 2.5 kg. Each session's spectrum: zimp analyze fft RUN/session.lcmlog --out RUN.
#   zimp campaign datasets/campaigns/gaits.yaml
campaign:
  name: gaits
  base_scenario: ../configs/scenarios/walk_2kg_cd.yaml
  set:
    scenario.name: gaits
    scenario.payload: 2.5
    scenario.controller: ../configs/controller.yaml
    scenario.forward_speed: 0.1
    scenario.duration: 30.0
    checks: {window_start_s: 3.0}
  axes:
    - name: gait
      key: scenario.gait
      values: [../configs/gait_back_diagonal_crawl_df07.yaml, ../configs/gait_circular_crawl_df07.yaml]
      labels: [back_diagonal, circular]
    - {name: seed, key: scenario.noise.seed, values: [1]}
  group_by: [gait]
