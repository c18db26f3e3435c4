# The stock arm: the lab's released passive arm (reference/aliengo.md, "The lab's released
# configuration"), front-mounted as in the paper, with the paper's stiffness (5, 15, 5). It is the
# stock arm because its figures come closer to the paper's than this project's first design
# (arm_rods.yaml): core/README.md "The lab's arm".
# Each link's frame has its origin at the joint it turns about; the lab's link 1 body sits 0.01 m
# behind joint 2, so its CoM and joint 3 are given here from joint 2 (0.08 - 0.01, 0.1817 - 0.01).
arm:
  mount: [0.285, 0.0, 0.13]         # joint 1 (yaw), trunk frame
  pitch_offset: [0.0598, 0.0, 0.034]  # joint 2 (pitch) from joint 1
  elbow_offset: [0.1717, 0.0, 0.1845] # joint 3 from joint 2
  ee_offset: [0.04, 0.0, -0.24]       # end-effector from joint 3: where disturbances are applied
  payload_offset: [0.04, 0.0, -0.25]  # the payload body
  link0: {mass: 0.554, com: [0.0248, 0.0, 0.0169], inertia: [1.587e-3, 1.908e-3, 1.904e-3]}
  link1: {mass: 0.554, com: [0.07, 0.0, 0.12], inertia: [4.57e-3, 3.831e-3, 1.409e-3], inertia_axes_rpy_deg: [0, 45, 0]}
  link2: {mass: 0.2, com: [0.0194, 0.0, -0.125], inertia: [2.051e-3, 0.807e-3, 2.013e-3]}
  link_radius: 0.015                # collision capsules joint to joint (ours; the lab's meshes are not released)
  # Nominal carrying position: the end-effector of the lab's zero pose (its springs' rest), the
  # payload 0.10 m above the trunk origin; the springs are preloaded so that it is the loaded
  # equilibrium, as for arm.yaml (core/README.md).
  nominal_ee: [0.5565, 0.0, 0.1085]
  joint_lower: [-1.5, -0.5, -2.0]
  joint_upper: [1.5, 2.0, 0.5]
  spring_sets:
    - payload_range: [0.0, 3.5]
      stiffness: [5.0, 15.0, 5.0]   # paper
      damping:
        ud: [0.3, 0.3, 0.3]
        cd: [2.7, 2.7, 2.7]         # paper (zeta 1.39 on this arm with 2.5 kg)
        od: [10.0, 10.0, 10.0]
    - payload_range: [3.5, 6.5]
      stiffness: [10.0, 30.0, 10.0]  # paper's springs x 2 (sagittal mode 1.29 Hz with 5 kg, as 1.27 with 2.5)
      damping:
        ud: [0.5, 0.5, 0.5]
        cd: [4.1, 4.1, 4.1]         # zimp analyze advise --payload 5 --step-frequency 0.5 --arm arm_lab.yaml
        od: [15.0, 15.0, 15.0]
    - payload_range: [6.5, 10.0]
      stiffness: [16.0, 48.0, 16.0]  # paper's springs x 3.2 (1.29 Hz with 8 kg)
      damping:
        ud: [0.8, 0.8, 0.8]
        cd: [6.6, 6.6, 6.6]         # zimp analyze advise --payload 8 --step-frequency 0.5 --arm arm_lab.yaml
        od: [25.0, 25.0, 25.0]
