#pragma once
// The arm's joint stiffness, spring rest, damping and payload mass from what the robot measures:
// encoder joints and velocities and the IMU on the moving base. The arm's geometry and link
// inertias are known; the payload's mass and the springs and dampers are not. In the base frame
// every point mass m_i of the arm (the links' CoMs, the payload) feels, besides its weight, the
// frame's fictitious forces; with the IMU's specific force f = R' (a - g) and rate w at the base
// origin the generalised force is sum J_i' m_i (-f - w' x r_i - w x (w x r_i) - 2 w x J_i dq).
// Over each window [t0, t1] the generalised momentum p = M(q) dq changes by the integral of the
// joint torques,
//   p(t1) - p(t0) = int -K (q - q0) - C dq + tau_base(q, dq, f, w, w') + h(q, dq) dt,
// which is linear in K, K q0, C and the payload (M, tau_g and h are affine in it), so one least
// squares over every window gives them. No accelerations are differentiated.

#include <optional>
#include <vector>

#include "zimp/core/params.hpp"

namespace zimp {

// One tick: time (s), joints, joint velocities, the IMU's specific force and rate (base frame,
// at the base origin). The angular acceleration is taken from the rates of successive samples.
struct ArmSample {
  double t = 0.0;
  Vec3 q = Vec3::Zero(), dq = Vec3::Zero(), specific_force = Vec3::Zero(), gyro = Vec3::Zero();
};

struct ArmIdentification {
  Vec3 stiffness = Vec3::Zero();  // N m/rad
  Vec3 rest = Vec3::Zero();       // q0, rad
  Vec3 damping = Vec3::Zero();    // N m s/rad
  double payload_kg = 0.0;
  int windows = 0;
  double residual_rms = 0.0;  // N m s: the momentum balance the fit leaves unexplained, per row
  double momentum_rms = 0.0;  // N m s: the momentum changes it explains, per row (for scale)
};

// Which IMU reading stands for the base's motion over a step between two samples (the joints'
// own terms are trapezoids either way).
enum class BaseMotionSampling {
  // The one of the sample that closes the step, with the joint states of both ends: the base
  // moves under the step's command, which is held over the tick (the legs' torques, on the robot
  // and in the simulator's plant), and a sample's IMU reading was taken under the command before
  // it. The stock rule of `zimp analyze identify`.
  StepEnd,
  // The mean of both samples' readings: a smooth base motion known at each sample.
  Trapezoid,
};

// Windows of `window_s` one after the other over `samples` (in time order; a gap longer than
// four sample periods starts a new window). nullopt when the windows give fewer than twice as
// many equations (three each) as unknowns, or the samples do not excite every unknown (the
// least-squares matrix is rank deficient).
std::optional<ArmIdentification> identify_arm(const ArmParams& geometry, const std::vector<ArmSample>& samples,
                                              double window_s, BaseMotionSampling sampling);

}  // namespace zimp
