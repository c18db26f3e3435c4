# zimp-observer: the end-effector wrench from the arm's encoders, springs and dampers and the
# arm's inertia on the moving base (controller/README.md "The observer").
observer:
  arm_config: arm.yaml          # relative to this file
  payload: 2.0                  # kg the arm carries: its weight is in the model (zimp session passes the scenario's)
  regime: cd                    # the arm's spring-damper set-up (zimp session passes the scenario's)
  gain: 40.0                    # 1/s: the residual follows the disturbance's joint torque with this bandwidth
  jacobian_damping: 0.005       # m: damped least squares for J^-T near a singular arm (biases the force by (0.005 / sigma_min)^2, 0.06 % at the nominal pose)
  stale_after_s: 0.004          # an ARM_STATE older than this against the tick's ALIENGO_STATE is not used
