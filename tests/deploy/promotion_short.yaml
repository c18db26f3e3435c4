# tests/deploy/promotion_test.cpp: the smallest check campaign for a promotion that must fail
# (one 3 s walk, 2 kg, CD), so the failed-record case costs a few seconds.
campaign:
  name: promotion_short
  base_scenario: ../../datasets/configs/scenarios/walk_2kg_cd.yaml
  set:
    scenario.name: promotion_short
    scenario.duration: 3.0
    checks: {window_start_s: 2.0}
  axes:
    - {name: regime, key: scenario.regime, values: [cd]}
