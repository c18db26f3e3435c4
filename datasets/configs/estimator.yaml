# The bridge's state estimator (deploy/README.md): base position and velocity from the IMU and the
# legs' kinematics. Noise figures are standard deviations.
estimator:
  contact_force_n: 20.0        # N: a foot force sensor above this is a foot on the ground
  accel_noise: 0.5             # m/s^2 / sqrt(Hz): the accelerometer, in the velocity's prediction
  position_noise: 0.01         # m / sqrt(s): the base position's process noise
  stance_foot_noise: 0.01      # m / sqrt(s): a foot on the ground slips
  swing_foot_noise: 10.0       # m / sqrt(s): a foot in the air is free
  kinematics_noise: 0.005      # m: the legs' forward kinematics (link lengths, encoders)
  foot_velocity_noise: 0.05    # m/s: a foot on the ground moves (rolling on its sphere, impacts)
  foot_height_noise: 0.02      # m: the ground's distance from the plane below
  ground_height: 0.0           # m
