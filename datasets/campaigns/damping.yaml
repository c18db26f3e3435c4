# Paper Fig. 7: the ZMP margin of the nominal MPC and the ARMPC (on the observer) walking the back-diagonal crawl at 0.1 m/s with
# UD, CD and OD arms carrying 2.5, 5 and 8 kg, on flat and rough ground (violins of the margin).
#   zimp campaign datasets/campaigns/damping.yaml [--jobs N]
campaign:
  name: damping
  base_scenario: ../configs/scenarios/walk_2kg_cd.yaml
  set:
    scenario.name: damping
    scenario.gait: ../configs/gait_back_diagonal_crawl_df08.yaml
    scenario.forward_speed: 0.1
    scenario.duration: 20.0           # s of walking after the start; the 36 sessions take ~1 min on 2 cores
    checks: {window_start_s: 3.0}   # after the stand-up and the start of walking
  axes:
    - {name: controller, key: scenario.controller, values: [../configs/controller.yaml, ../configs/controller_armpc_observer.yaml],
       labels: [nominal, armpc-observer]}
    - {name: regime, key: scenario.regime, values: [ud, cd, od]}
    - {name: payload, key: scenario.payload, values: [2.5, 5.0, 8.0]}
    - name: terrain
      key: scenario.terrain
      values: [{type: flat}, {type: rough, seed: 3, amplitude: 0.03, wavelength: 0.4}]
      labels: [flat, rough]
    - {name: seed, key: scenario.noise.seed, values: [1]}
  group_by: [regime, payload, terrain, controller]
  violin: {x: regime, panels: [controller, payload]}
