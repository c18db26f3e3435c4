# Pull-release (the paper's hardware test, here simulated): ramp to 20 N, hold 3 s, release.
scenario:
  name: pull_release_2kg_cd
  robot: ../aliengo.yaml
  arm: ../arm.yaml
  payload: 2.0
  regime: cd
  controller: ../controller.yaml
  observer: ../observer.yaml
  terrain: {type: flat}
  disturbances:
    - {type: pull_release, start: 2.0, amplitude: 20.0, ramp: 1.0, hold: 3.0, direction: [1, 0, 0]}
  duration: 10.0
  timing: lockstep
