# The paper's Fig. 6 (left): end-effector tracking while standing, the ARMPC on the base, 2 kg, CD
# arm; the end-effector asked to follow 0.1 m at 0.4 Hz along world y from 3 s (anchored where it
# is then), 20 s. The checks report the tracking error from 5 s (eef_*).
scenario:
  name: lab_ee_sine
  robot: ../aliengo.yaml
  arm: ../arm.yaml
  payload: 2.0
  regime: cd
  controller: ../controller_armpc.yaml
  observer: ../observer.yaml
  gait: ../gait_back_diagonal_crawl_df08.yaml
  terrain: {type: flat}
  ee_reference: {type: sine, axis: y, amplitude: 0.1, frequency: 0.4, start: 3.0}
  duration: 20.0
  timing: lockstep
  noise: {seed: 1}
