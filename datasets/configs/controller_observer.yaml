# The stock controller (controller.yaml) with one change: the MPC's external wrench is the arm's
# static weight plus zimp-observer's ZIMP_WRENCH (wrench_source: observer), for comparing the two on
# Table I (controller/README.md "The observer"). Everything else is controller.yaml's; keep them in step.
# zimp-controller: the nominal SRBD MPC with the ZMP constraint (paper's PACC baseline), crawl
# gaits, stand and safe mode. Every field: controller/README.md. Paths are relative to this file.
controller:
  robot_config: aliengo.yaml
  gait_config: gait_back_diagonal_crawl_df08.yaml

  stand:                         # PD toward robot.standing.joints
    kp: [250, 250, 250]
    kd: [8, 8, 8]
    ramp_s: 1.0                  # blend from the first measured pose to the standing pose
    gravity_feedforward: true    # -J^T f with the weight split over the feet

  safety:                        # a fall: the robot config's fall limits (aliengo.yaml)
    stale_after_s: 0.02          # gap between ALIENGO_STATE utimes (10 ticks at 500 Hz)
    aux_stale_after_s: 0.05      # older ARM_STATE / ZIMP_WRENCH are not used
    quaternion_tolerance: 1.0e-3
    damping_kd: [4, 4, 4]
    max_solver_failures: 5       # consecutive failed (or late) solves held on the last plan, then damping
    solve_deadline_s: 0.02       # > 0: a solve the node timed longer than this is late (hold, then damping);
                                 # the plan period (update_every ticks). 0: none (mpc.solver ipopt needs 27-40 ms)

  walk:
    autostart_after_s: -1        # < 0: stand until ZIMP_TELEOP START; else walk this long after the first state
    velocity: [0.1, 0.0, 0.0]    # for autostart: forward, lateral m/s, yaw rad/s (base frame)
    max_acceleration: 0.1        # m/s^2, velocity ramp on start and stop
    start_delay_s: 1.0           # four feet down after the start before the first lift-off
    velocity_trim_gain: 0.3      # 1/s: heading-frame trim, integral of commanded minus measured velocity (1.0 raised
                                 # Table I's sinusoid GRF effort to 24.8 N and impulse violations to 5.5 %)
    velocity_trim_limit: 0.15    # m/s per axis (lab's); reset whenever the command is zero

  swing:
    kp: [60, 60, 60]
    kd: [2, 2, 2]
    foothold_velocity_gain: 0.05 # Raibert k in p = hip + v_des T_stance/2 + k (v - v_des)
    foothold_lateral_offset: 0.0 # m outward from the hip
    touchdown_depth: 0.0125      # m below the ground at the end of the swing (0.005 without the feed-forwards: README "Swing legs' weight")
    foothold_zmp_shift: 0.0      # 0..1: footholds move by this share of the arm's static ZMP offset
    max_reach: 0.2               # m: footholds stay this close (xy) to the hip where the plan puts it at touchdown (0.17: the circular 5 kg crawl fell)
    early_touchdown_phase: 0.5   # a swing foot down past this phase is in stance from then on (1: never)
    late_touchdown_max_s: 0.1    # s: a foot not down when its swing ends reaches down this long at most
    late_reach_speed: 0.2        # m/s: how fast it reaches down meanwhile
    gravity_feedforward: true    # tau_ff holds the swing leg's own weight (controller/README.md "Swing legs' weight")
    inertia_feedforward: true    # tau_ff adds M qdd + C qd along the swing's path (the same section)
    foothold_edges:              # footholds kept off the map's edges (controller/README.md "Footholds off edges")
      clearance: 0.04            # m from the foot's centre (radius 0.0265) to the nearest edge (0: off)
      step: 0.04                 # m: neighbouring columns this far apart in height meet at an edge (voxels: 0.05)
      search: 0.1                # m: how far from the Raibert foothold a clear one is looked for

  stance:                        # joint PD on top of tau = -J^T f
    kp: [0, 0, 0]
    kd: [0, 0, 0]                # 1 took its torque out of the forces the MPC asked for (Table I's impulse 0.16 -> 0.00 %)
    damping_compensation: true   # tau_ff adds robot.joint_damping x dq: the actuators' own damping, taken out the same way

  mpc:
    solver: structured           # structured (Riccati interior point) | ipopt (the reference it is checked against)
    dt: 0.05                     # s between nodes
    horizon: 20                  # nodes: 1.0 s, sees the next two lift-offs
    update_every: 10             # ALIENGO_STATE ticks between solves (20 ms at 500 Hz)
    apply_after_ticks: 0         # 0: solve and apply in the tick; d: solve beside the ticks, apply d ticks later
    mass: 24.64                  # kg, robot without arm; arm and payload enter as the disturbance wrench
    inertia: model               # kg m^2 about the CoM, base axes: trunk and legs in the standing pose (0.241, 0.895, 0.912)
    com_offset: model            # base frame: their CoM (-0.0026, 0.0021, -0.0142); or a vector
    mu: 0.6                      # friction cone; the MPC's pyramid is inscribed (mu / sqrt 2 per axis)
    fz_min: 5.0                  # N per stance foot
    fz_max: 250.0
    zmp_margin: 0.04             # m (paper): what the checks test and the sway aims past
    zmp_backoff: 0.01            # m the ZMP rows keep beyond zmp_margin (the plan's own back-off from the checked margin)
    zmp_row_margin_two_leg: 0.0   # m: the rows' margin instead when the gait has two-leg phases (duty 0.7: README "Duty 0.7")
    base_height: 0.35
    max_position_lead: 0.25      # m the position reference may run ahead of the CoM (sway included)
    max_yaw_lead: 0.1            # rad the yaw reference may run ahead of the measured yaw (turns)
    sway_gain: 1.0               # 0..1: how far the reference moves the static ZMP into the coming support
    sway_lead_s: 0.2             # s: that support is the feet that stay down this long
    sway_lead_turn_s: 0.3        # s: the same while turning in place (0.2 falls 3.7 s into a 0.2 rad/s turn)
    max_sway_onto_segment: 0.34  # m: a two-leg segment nearer the static ZMP is aimed at; a farther one: the middle of the supports around it
    sway_time_constant_s: 0.15   # s: first-order lag of the sway reference along the horizon
    sway_centering: 1.0          # 0..1: aim the static ZMP this far toward the support's centroid (load sharing)
    sway_extra_inset: 0.01       # m: aim the static ZMP this much deeper inside the support than zmp_margin
    weights:
      rpy: [1000, 1000, 50]      # roll and pitch held hard: at 300 the 8 kg CD and OD arms fell (checks/README.md, Fig. 7)
      position: [70, 70, 1000]   # horizontal position loosely held: less horizontal GRF (Table I)
      angular_velocity: [2, 2, 2]
      linear_velocity: [2, 2, 20]
      force: 1.0e-5
      slack_linear: 1.0e3        # per metre of ZMP slack per node
      slack_quadratic: 1.0e5

  # The paper's nominal: the arm and payload are a fixed external wrench, their weight at their
  # static pose. none | static_arm | observer (ZIMP_WRENCH's end-effector wrench on top of it).
  # The controller never reads SIM_TRUTH (the plant's truth is for the checks).
  wrench_source: observer
  static_arm:
    arm_config: arm.yaml         # the arm model; its nominal_ee pose is where the weight sits
    payload: 2.0                 # kg at the end-effector, as the operator loaded it
