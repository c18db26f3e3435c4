# Issue 5's acceptance walk as one command: both crawls (0.5 Hz, duty factor 0.8, the lab's)
# with 2 and 5 kg on the CD arm, 0.1 m/s, 60 s on flat ground, each through `zimp session`, with
# the nominal MPC and the ARMPC on the observer.
# Each run's session.json has mean_forward_speed_mps; its verdict.json the fall and the margins.
#   zimp campaign datasets/campaigns/walking.yaml [--jobs N]     (8 sessions, ~1 min on 2 cores)
campaign:
  name: walking
  base_scenario: ../configs/scenarios/walk_2kg_cd.yaml
  set:
    scenario.name: walking
    scenario.forward_speed: 0.1
    scenario.duration: 60.0
    checks: {window_start_s: 3.0}
  axes:
    - {name: controller, key: scenario.controller, values: [../configs/controller.yaml, ../configs/controller_armpc_observer.yaml],
       labels: [nominal, armpc-observer]}
    - name: gait
      key: scenario.gait
      values: [../configs/gait_back_diagonal_crawl_df08.yaml, ../configs/gait_circular_crawl_df08.yaml]
      labels: [back_diagonal, circular]
    - {name: payload, key: scenario.payload, values: [2.0, 5.0]}
    - {name: seed, key: scenario.noise.seed, values: [1]}
  group_by: [gait, payload, controller]
