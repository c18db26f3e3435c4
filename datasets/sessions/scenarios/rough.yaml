# Golden: walking as golden_walk on rough ground (seeded height map, 3 cm, 0.4 m wavelength), 2 kg CD, with sensor noise.
scenario:
  name: golden_rough
  robot: ../../configs/aliengo.yaml
  arm: ../../configs/arm.yaml
  payload: 2.0
  regime: cd
  controller: ../../configs/controller.yaml
  observer: ../../configs/observer.yaml
  gait: ../../configs/gait_back_diagonal_crawl_df08.yaml
  forward_speed: 0.1
  walk_start: 0.5
  terrain: {type: rough, seed: 3, amplitude: 0.03, wavelength: 0.4}
  duration: 4.0
  timing: lockstep
  noise: {seed: 2, joint_position: 0.001, joint_velocity: 0.01, gyro: 0.001, accelerometer: 0.01}
