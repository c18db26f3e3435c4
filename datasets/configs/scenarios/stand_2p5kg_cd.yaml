# Stand 10 s with the CD arm and 2.5 kg on flat ground (the smallest session).
scenario:
  name: stand_2p5kg_cd
  robot: ../aliengo.yaml
  arm: ../arm.yaml
  payload: 2.5
  regime: cd
  controller: ../controller.yaml
  observer: ../observer.yaml
  terrain: {type: flat}
  duration: 10.0
  timing: lockstep
