# Paper Table I, sinusoid: 20 N at 1 Hz along world x at the end-effector, 2 kg, CD.
scenario:
  name: sinusoid_2kg_cd
  robot: ../aliengo.yaml
  arm: ../arm.yaml
  payload: 2.0
  regime: cd
  controller: ../controller.yaml
  observer: ../observer.yaml
  gait: ../gait_back_diagonal_crawl_df08.yaml
  forward_speed: 0.1
  terrain: {type: flat}
  disturbances:
    - {type: sinusoid, start: 2.0, amplitude: 20.0, frequency: 1.0, duration: 15.0}
  duration: 20.0
  timing: lockstep
