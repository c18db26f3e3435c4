# `zimp promote`'s check campaign (deploy/README.md "Promotion"): three short walks, one per arm
# regime, 2 kg, flat ground, the back-diagonal crawl at 0.1 m/s, every invariant at its stock
# threshold (the MPC deadline included: in lockstep a solve is timed by its own CPU time). zimp
# promote runs a copy with scenario.controller set to the config under test and each session as
# processes (`zimp session --execution processes`), the binary under test as zimp-controller.
#   zimp promote --controller build/release/controller/zimp-controller --config datasets/configs/controller.yaml
campaign:
  name: promotion
  base_scenario: ../configs/scenarios/walk_2kg_cd.yaml
  set:
    scenario.name: promotion
    scenario.payload: 2.0
    scenario.forward_speed: 0.1
    scenario.duration: 4.0
    checks: {window_start_s: 2.0}
  axes:
    - {name: regime, key: scenario.regime, values: [ud, cd, od]}
