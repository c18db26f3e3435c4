# This project's first passive 3-joint arm, two uniform rods (geometry of our design; see
# ../../core/README.md). Not the stock arm (that is the lab's, arm.yaml): kept as a second,
# different arm for the tests and for comparison, `--arm datasets/configs/arm_rods.yaml`.
arm:
  mount: [0.25, 0.0, 0.06]        # joints 1 (yaw) and 2 (pitch), base frame
  link1_length: 0.30
  link2_length: 0.30
  link1_mass: 0.75                # uniform rods; arm mass 1.5 kg (paper)
  link2_mass: 0.75
  link_radius: 0.015
  # Nominal carrying position, base frame: the load at about the robot's CoM height (elbow up).
  # 0.60 m makes the paper's c = 2.7 critically damp the sagittal mode with 2.5 kg (core/README.md).
  nominal_ee: [0.60, 0.0, -0.02]
  joint_lower: [-1.5, -2.0, -0.2]
  joint_upper: [1.5, 1.0, 2.8]
  spring_sets:
    - payload_range: [0.0, 3.5]
      stiffness: [5.0, 15.0, 5.0]   # paper
      damping:
        ud: [0.3, 0.3, 0.3]
        cd: [2.7, 2.7, 2.7]         # paper: CD with 2.5 kg
        od: [10.0, 10.0, 10.0]
    - payload_range: [3.5, 6.5]
      stiffness: [10.0, 30.0, 10.0]  # paper's springs x 2 (fitted for 5 kg)
      damping:
        ud: [0.5, 0.5, 0.5]
        cd: [3.9, 3.9, 3.9]         # zimp analyze advise --payload 5 --step-frequency 0.5
        od: [15.0, 15.0, 15.0]
    - payload_range: [6.5, 10.0]
      stiffness: [16.0, 48.0, 16.0]  # paper's springs x 3.2 (fitted for 8 kg)
      damping:
        ud: [0.7, 0.7, 0.7]
        cd: [5.8, 5.8, 5.8]         # zimp analyze advise --payload 8 --step-frequency 0.5
        od: [22.5, 22.5, 22.5]
