# Paper Table I: violations, RMS pitch and roll and horizontal GRF effort of each controller with
# 2 kg (CD arm), back-diagonal crawl (duty 0.8, the lab's) at 0.1 m/s: flat, 8 impulses of 30 N for 0.2 s, a 20 N 1 Hz
# sinusoid along world x at the end-effector. Controllers: the nominal MPC with the stock static
# arm wrench, the same reading zimp-observer's ZIMP_WRENCH (controller_observer.yaml), and the
# ARMPC, alone and with the observer's end-effector force (controller_armpc_observer.yaml).
#   zimp campaign datasets/campaigns/table1.yaml [--jobs N]
campaign:
  name: table1
  base_scenario: ../configs/scenarios/walk_2kg_cd.yaml
  set:
    scenario.name: table1
    scenario.payload: 2.0
    scenario.regime: cd
    scenario.gait: ../configs/gait_back_diagonal_crawl_df08.yaml
    scenario.forward_speed: 0.1
    scenario.duration: 20.0
    checks: {window_start_s: 2.0}
    # Encoder and IMU noise, so that the seeds differ (a noiseless lockstep session is one run).
    scenario.noise: {seed: 1, joint_position: 0.001, joint_velocity: 0.02, gyro: 0.005, accelerometer: 0.05}
  axes:
    - {name: controller, key: scenario.controller,
       values: [../configs/controller.yaml, ../configs/controller_observer.yaml, ../configs/controller_armpc.yaml, ../configs/controller_armpc_observer.yaml],
       labels: [nominal, nominal_observer, armpc, armpc_observer]}
    - name: disturbance
      key: scenario.disturbances
      values:
        - []
        - [{type: impulse_train, start: 2.0, amplitude: 30.0, count: 8, pulse_width: 0.2, period: 2.0, direction: [1, 0, 0]}]
        - [{type: sinusoid, start: 2.0, amplitude: 20.0, frequency: 1.0, duration: 17.0}]
      labels: [flat, impulse, sinusoid]
    - {name: seed, key: scenario.noise.seed, values: [1, 2, 3]}
  group_by: [disturbance, controller]
  violin: {x: controller, panels: [disturbance]}
