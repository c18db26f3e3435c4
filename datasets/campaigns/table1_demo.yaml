# scripts/demo: Table I reduced to short runs (12 s instead of 20 s; 5 impulses instead of 8):
# the nominal MPC and the ARMPC on the observer, 2 kg, CD arm, back-diagonal crawl at 0.1 m/s,
# flat / impulse / sinusoid.
#   zimp campaign datasets/campaigns/table1_demo.yaml
campaign:
  name: table1_demo
  base_scenario: ../configs/scenarios/walk_2kg_cd.yaml
  set:
    scenario.name: table1_demo
    scenario.payload: 2.0
    scenario.regime: cd
    scenario.gait: ../configs/gait_back_diagonal_crawl_df08.yaml
    scenario.forward_speed: 0.1
    scenario.duration: 12.0           # reduced: 10 s of walking (5 of the 8 impulses)
    checks: {window_start_s: 2.0}
  axes:
    - {name: controller, key: scenario.controller, values: [../configs/controller.yaml, ../configs/controller_armpc_observer.yaml],
       labels: [nominal, armpc-observer]}
    - name: disturbance
      key: scenario.disturbances
      values:
        - []
        - [{type: impulse_train, start: 2.0, amplitude: 30.0, count: 8, pulse_width: 0.2, period: 2.0, direction: [1, 0, 0]}]
        - [{type: sinusoid, start: 2.0, amplitude: 20.0, frequency: 1.0, duration: 17.0}]
      labels: [flat, impulse, sinusoid]
    - {name: seed, key: scenario.noise.seed, values: [1]}
  group_by: [disturbance, controller]
  violin: {x: controller, panels: [disturbance]}
