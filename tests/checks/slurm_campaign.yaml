# tests/checks/slurm_localhost_test.sh: two short walking sessions (nominal MPC, 2 kg, UD and CD
# arm, 3 s) run by both backends; lockstep sessions are deterministic, so the aggregates match.
# The MPC deadline is the one check of the machine rather than the run (a solve timed while the
# test machine is loaded), so it is left out here: its 20 ms flipped `passed` under load. The
# test script runs a copy of this file with a deadline-free controller (the same reason).
campaign:
  name: slurm_localhost
  base_scenario: ../../datasets/configs/scenarios/walk_2kg_cd.yaml
  set:
    scenario.name: slurm_localhost
    scenario.payload: 2.0
    scenario.gait: ../../datasets/configs/gait_back_diagonal_crawl_df07.yaml
    scenario.forward_speed: 0.1
    scenario.duration: 3.0
    checks: {window_start_s: 1.0, mpc_deadline_s: 1000.0}
  axes:
    - {name: regime, key: scenario.regime, values: [ud, cd]}
  violin: {x: regime}
