# Unitree Aliengo, from ../shared/reference/aliengo.md. Base frame at the trunk's geometric
# centre, x forward, y left, z up. Links are given for the front-right leg; the model mirrors them.
robot:
  name: aliengo
  trunk:
    mass: 13.042
    com: [0.00846, 0.00404, -0.00076]
    inertia: [0.0334, 0.1612, 0.1747]     # about base axes
  hip_positions:
    FR: [0.2399, -0.051, 0.0]
    FL: [0.2399, 0.051, 0.0]
    RR: [-0.2399, -0.051, 0.0]
    RL: [-0.2399, 0.051, 0.0]
  thigh_offset: 0.083
  thigh_length: 0.25
  calf_length: 0.25
  foot_radius: 0.0265
  links:
    hip:   {mass: 1.993, com: [-0.022191, -0.015144, -1.5e-05], inertia: [0.00558695, 0.00491009, 0.00290132]}
    thigh: {mass: 0.639, com: [-0.005607, 0.003877, -0.048199], inertia: [0.0058474, 0.00571186, 0.000324584]}
    calf:  {mass: 0.267, com: [0.00215606, 4.88e-05, -0.166671], inertia: [0.00690975, 0.00689712, 5.4885e-05]}
  joint_limits:                       # hip, thigh, calf (rad)
    lower: [-1.22173, -2.094, -2.77507]
    upper: [1.22173, 4.189, -0.645772]
  torque_limits: [35.278, 35.278, 44.4]     # N m
  velocity_limits: [20.0, 20.0, 15.89]      # rad/s
  armature: [0.01, 0.015, 0.024]            # kg m^2, reflected rotor inertia
  friction_loss: [0.2, 0.3, 0.5]            # N m
  joint_damping: [0.1, 0.2, 0.3]            # N m s/rad
  standing:
    height: 0.35
    joints: [0.0, 0.9, -1.8]
  control_period_s: 0.002                   # the low level's 500 Hz tick: one ALIENGO_STATE, one ALIENGO_COMMAND
  fall:                                     # one definition for the plant, the controller and the checks
    min_base_height: 0.15                   # m of the base above the ground under it
    max_tilt_deg: 40                        # of the base z axis from vertical
