# The bridge's safety supervisor (deploy/README.md "The safety supervisor"): its watchdogs,
# clamps, and what it does on a fault. Every key is required; the robot's joint range, torque and
# velocity limits come from the robot config the bridge names.
supervisor:
  startup_timeout_s: 3.0         # no ALIENGO_COMMAND this long after the first state: fault
  command_timeout_s: 0.02        # 10 ticks at 500 Hz without a new ALIENGO_COMMAND: fault
  max_command_lag_s: 0.05        # the command answers a state 25 ticks older than the latest: fault (a controller
                                 # that far behind, or a queue drained late whose old packets look fresh)
  state_timeout_s: 0.02          # 10 ticks without a new robot state: fault
  max_tick_gap_s: 0.05           # the bridge's own loop this late (25 ticks): fault (the motors held an old command)
  frozen_state_ticks: 25         # 50 ms of bit-identical joints and IMU: fault (a frozen link)
  max_tilt_rad: 0.5              # the IMU's z axis from vertical (MIT Cheetah's safety checker)
  max_zmp_outside_m: 0.05        # the ZMP from the IMU this far outside the stance feet's polygon ...
  zmp_outside_s: 0.2             # ... this long: fault (a crawl's 3-foot triangle, the robot tipping over an edge)
  joint_limit_margin_rad: 0.05   # position targets stay this far inside the joint range
  max_kp: 300.0                  # N m/rad: gains above these are clamped (the stand uses 250)
  max_kd: 20.0                   # N m s/rad
  soft_start_s: 0.5              # gains and feed-forward ramp up over this on taking control
  damping_kd: [4.0, 4.0, 4.0]    # N m s/rad: Damping (the controller's own damping gains)
  damping_s: 0.3                 # in Damping before lying down (the legs sink; the move then folds them)
  lie_down_joints: [0.0, 1.2, -2.6]   # the folded pose (hip, thigh, calf), rad
  lie_down_s: 1.5                # the move to it
  lie_down_kp: [40.0, 40.0, 40.0]
  lie_down_kd: [3.0, 3.0, 3.0]
