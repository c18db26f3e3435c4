# Golden: stand 3 s with the CD arm and 2.5 kg on flat ground (the stand ramp and PD).
scenario:
  name: golden_stand
  robot: ../../configs/aliengo.yaml
  arm: ../../configs/arm.yaml
  payload: 2.5
  regime: cd
  controller: ../../configs/controller.yaml
  observer: ../../configs/observer.yaml
  gait: ../../configs/gait_back_diagonal_crawl_df08.yaml  # the controller's (recorded, so that a replay finds it)
  terrain: {type: flat}
  duration: 3.0
  timing: lockstep
