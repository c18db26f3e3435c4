#pragma once
// The arm's joint stiffness, spring rest, damping and payload mass from what the robot measures:
// encoder joints and velocities and the IMU on the moving base. The arm's geometry and link
// inertias are known; the payload's mass and the springs and dampers are not. In the base frame
// every point mass m_i of the arm (the links' CoMs, the payload) feels, besides its weight, the
// frame's fictitious forces; with the IMU's specific force f = R' (a - g) and rate w at the base
// origin the generalised force is sum J_i' m_i (-f - w' x r_i - w x (w x r_i) - 2 w x J_i dq).
// Over each step between two samples the generalised momentum p = M(q) dq changes by the
// integral of the joint torques,
//   p(t1) - p(t0) = int -K (q - q0) - C dq + tau_base(q, dq, f, w, w') + h(q, dq) dt
// (for the simulator's Euler step its own form, M(q0) (dq1 - dq0) = dt (forces at the opening
// state, the dampers' at the closing velocity), StepRule::EulerStep), which is linear in K, K q0,
// C and the payload (M, tau_g and h are affine in it). The steps' balances are summed over
// windows under a Hann weight (zero at a window's ends, so a single sample's noisy velocity does
// not enter whole), and one least squares over every window gives the unknowns. No
// accelerations are differentiated; the dampers' integral over a step is its change of position.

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

// Where over each step between two samples the fit takes each term: how the samples were made.
enum class StepRule {
  // A continuous arm on a base moved by a command held over each tick (the robot): the joints'
  // own terms as trapezoids (the dampers' as the change of position), the base's terms at both ends under the IMU reading of the sample
  // that closes the step (that reading was taken under the step's command). `zimp analyze
  // identify`'s rule for a log without SIM_TRUTH.
  HeldBase,
  // A continuous arm on a smooth base motion known at each sample: trapezoids of every term but
  // the dampers' (the change of position).
  Smooth,
  // The simulator's plant, one semi-implicit Euler step per sample (MuJoCo's Euler: the new
  // velocity from the forces at the opening state with the joints' damping implicit, that is at
  // the closing velocity; the positions advanced by the new velocity): the springs, the arm's own
  // velocity terms and the base's at the opening sample (its joints and rate; the specific force
  // the closing sample's accelerometer read, the step's own), the dampers at the closing
  // sample's velocity. One physics step per sample (the plant's sessions run one a tick): with
  // several, neither the change of position nor the accelerometer's mean is the last step's. The
  // rule for a log with SIM_TRUTH.
  EulerStep,
};

// Windows of `window_s`, one every half window, over `samples` (in time order; a gap longer than
// four sample periods ends the windows before it and starts new ones after it). nullopt when the
// windows give fewer than twice as many equations (three each) as unknowns, or the samples do not
// excite every unknown (the least-squares matrix is rank deficient).
std::optional<ArmIdentification> identify_arm(const ArmParams& geometry, const std::vector<ArmSample>& samples,
                                              double window_s, StepRule rule);

}  // namespace zimp
