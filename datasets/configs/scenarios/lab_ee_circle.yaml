# The paper's Fig. 6 (right): end-effector tracking while standing, the ARMPC on the base, 2 kg, CD
# arm; the end-effector asked to circle in the world y-z plane, radius 0.1 m at 0.25 Hz, about
# where it is at 3 s (the radius grown over the first turn), 20 s. The checks report the tracking
# error from 5 s (eef_*).
scenario:
  name: lab_ee_circle
  robot: ../aliengo.yaml
  arm: ../arm.yaml
  payload: 2.0
  regime: cd
  controller: ../controller_armpc.yaml
  observer: ../observer.yaml
  gait: ../gait_back_diagonal_crawl_df08.yaml
  terrain: {type: flat}
  ee_reference: {type: circle, plane: yz, radius: 0.1, frequency: 0.25, start: 3.0}
  duration: 20.0
  timing: lockstep
  noise: {seed: 1}
