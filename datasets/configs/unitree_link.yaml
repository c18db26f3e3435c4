# zimp-bridge --link unitree (deploy/README.md "The Unitree link"): the Aliengo's low level over
# the Unitree legacy SDK's UDP. Foot forces: N = scale (raw - offset) per foot, FR, FL, RR, RL;
# calibrate offset with the feet in the air and scale against the robot's weight on four feet.
unitree_link:
  robot_ip: 192.168.123.10     # the motion controller
  local_port: 8082
  robot_port: 8007
  power_protect_level: 1       # the SDK's Safety::PowerProtect (1 .. 10, tenths of the motors' power; 0: off)
  foot_force_offset: [0, 0, 0, 0]          # raw counts, feet in the air (uncalibrated)
  foot_force_scale: [1.0, 1.0, 1.0, 1.0]   # N per count (uncalibrated)
  contact_force_n: 20.0        # N: foot_contact above this
