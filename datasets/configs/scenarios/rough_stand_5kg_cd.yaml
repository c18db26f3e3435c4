# Standing on rough ground (seeded height map, 3 cm, 0.4 m wavelength) with 5 kg, CD.
scenario:
  name: rough_stand_5kg_cd
  robot: ../aliengo.yaml
  arm: ../arm.yaml
  payload: 5.0
  regime: cd
  controller: ../controller.yaml
  observer: ../observer.yaml
  terrain: {type: rough, seed: 3, amplitude: 0.03, wavelength: 0.4}
  duration: 10.0
  timing: lockstep
