# Pull-release while walking (the paper's hardware test, Fig. 8, here simulated): 2 kg, CD arm,
# back-diagonal crawl (duty 0.8) at 0.1 m/s; the end-effector pulled along the direction of the
# lab's standing pull (15, 10, -5) N, scaled to 10 N, for 3 s after a 0.5 s ramp from 5 s of the
# session, then released at once; metrics from 3 s. The nominal MPC and the ARMPC, each on the
# static arm and on the observer's estimate, 3 seeds (at the lab's full 18.7 N, and at 14 N,
# every controller falls during the pull).
#   zimp campaign datasets/campaigns/pull_release.yaml [--jobs N]
campaign:
  name: pull_release
  base_scenario: ../configs/scenarios/walk_2kg_cd.yaml
  set:
    scenario.name: pull_release_walk
    scenario.payload: 2.0
    scenario.regime: cd
    scenario.gait: ../configs/gait_back_diagonal_crawl_df08.yaml
    scenario.forward_speed: 0.1
    scenario.duration: 16.0
    scenario.disturbances:
      - {type: pull_release, start: 5.0, amplitude: 10.0, ramp: 0.5, hold: 3.0, direction: [0.8018, 0.5345, -0.2673]}
    checks: {window_start_s: 3.0}
    scenario.noise: {seed: 1, joint_position: 0.001, joint_velocity: 0.02, gyro: 0.005, accelerometer: 0.05}
  axes:
    - {name: controller, key: scenario.controller,
       values: [../configs/controller.yaml, ../configs/controller_observer.yaml, ../configs/controller_armpc.yaml, ../configs/controller_armpc_observer.yaml],
       labels: [nominal, nominal_observer, armpc, armpc_observer]}
    - {name: seed, key: scenario.noise.seed, values: [1, 2, 3]}
  group_by: [controller]
