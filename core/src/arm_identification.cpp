#include "zimp/core/arm_identification.hpp"

#include <Eigen/QR>
#include <cmath>

#include "zimp/core/arm_model.hpp"

namespace zimp {
namespace {

constexpr int kUnknowns = 10;  // stiffness (3), stiffness x rest (3), damping (3), payload

// What the fit needs at one sample, split into the part without the payload and the payload's
// share per kilogram (M, the torques and the angular-acceleration lever are affine in it).
struct SampleTerms {
  Vec3 momentum0, momentum_per_kg;  // M dq
  Vec3 torque0, torque_per_kg;      // the base frame's forces on the points, and h(q, dq)
  Mat3 lever0, lever_per_kg;        // sum m_i J_i' [r_i]x: times w' gives -sum J_i' m_i (w' x r_i)
};

// sum over the points of J_i' m_i (-f - w x (w x r_i) - 2 w x J_i dq), and sum m_i J_i' [r_i]x.
void base_frame_terms(const ArmParams& arm, double payload_kg, const ArmSample& s, Vec3& torque, Mat3& lever) {
  torque.setZero();
  lever.setZero();
  const Vec3& w = s.gyro;
  for (const ArmPoint& p : arm_points(arm, payload_kg, s.q)) {
    if (p.mass == 0.0) continue;
    const Vec3 force = p.mass * (-s.specific_force - w.cross(w.cross(p.position)) - 2.0 * w.cross(p.jacobian * s.dq));
    torque += p.jacobian.transpose() * force;
    Mat3 cross;
    cross << 0, -p.position.z(), p.position.y(), p.position.z(), 0, -p.position.x(), -p.position.y(), p.position.x(), 0;
    lever += p.mass * p.jacobian.transpose() * cross;
  }
}

SampleTerms terms_at(const ArmParams& arm, const ArmSample& s) {
  SampleTerms t;
  t.momentum0 = arm_mass_matrix(arm, 0.0, s.q) * s.dq;
  t.momentum_per_kg = arm_mass_matrix(arm, 1.0, s.q) * s.dq - t.momentum0;
  Vec3 torque1;
  Mat3 lever1;
  base_frame_terms(arm, 0.0, s, t.torque0, t.lever0);
  base_frame_terms(arm, 1.0, s, torque1, lever1);
  // The links' own rotational inertia under the base's angular acceleration: -sum J_w,i' I_i w'.
  const Mat3 rotational = arm_rotational_inertia(arm, s.q).joint_map.transpose();
  t.lever0 -= rotational;
  lever1 -= rotational;
  t.torque0 += arm_momentum_velocity_term(arm, 0.0, s.q, s.dq);
  t.torque_per_kg = torque1 + arm_momentum_velocity_term(arm, 1.0, s.q, s.dq) - t.torque0;
  t.lever_per_kg = lever1 - t.lever0;
  return t;
}

// A sample's arm state under another sample's IMU reading.
ArmSample with_imu_of(ArmSample s, const ArmSample& reading) {
  s.specific_force = reading.specific_force;
  s.gyro = reading.gyro;
  return s;
}

}  // namespace

std::optional<ArmIdentification> identify_arm(const ArmParams& geometry, const std::vector<ArmSample>& samples,
                                              double window_s, BaseMotionSampling sampling) {
  if (samples.size() < 2 || !(window_s > 0)) return std::nullopt;
  double period = samples[1].t - samples[0].t;
  for (std::size_t i = 1; i < samples.size(); ++i) period = std::min(period, samples[i].t - samples[i - 1].t);
  if (!(period > 0)) return std::nullopt;

  // One window's rows: 3 equations (one per joint) over the unknowns.
  std::vector<Eigen::Matrix<double, 3, kUnknowns>> rows;
  std::vector<Vec3> rhs;
  Eigen::Matrix<double, 3, kUnknowns> a = Eigen::Matrix<double, 3, kUnknowns>::Zero();
  Vec3 torque_integral = Vec3::Zero();
  SampleTerms first = terms_at(geometry, samples[0]), last = first;
  double start = samples[0].t;
  auto close_window = [&](const SampleTerms& end) {
    a.col(9) -= end.momentum_per_kg - first.momentum_per_kg;
    rows.push_back(a);
    rhs.push_back(end.momentum0 - first.momentum0 - torque_integral);
  };
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const ArmSample& s0 = samples[i - 1];
    const ArmSample& s1 = samples[i];
    const SampleTerms t1 = terms_at(geometry, s1);
    // The step's opening state under the IMU reading that stands for the step.
    const SampleTerms t0 = sampling == BaseMotionSampling::StepEnd ? terms_at(geometry, with_imu_of(s0, s1)) : last;
    const double dt = s1.t - s0.t;
    if (dt > 4 * period) {  // a gap: what happened in it is unknown
      a.setZero();
      torque_integral.setZero();
      first = t1;
      start = s1.t;
      last = t1;
      continue;
    }
    // Trapezoids of the integrand's columns: -q (stiffness), 1 (stiffness x rest), -dq (damping),
    // the payload's torque per kg (less its momentum change, at the window's end); the torque
    // without the payload goes to the right-hand side with the momentum change. The base's terms
    // at each end under the IMU reading `sampling` picks (StepEnd: the closing sample's at both).
    for (int j = 0; j < 3; ++j) {
      a(j, j) -= 0.5 * dt * (s0.q[j] + s1.q[j]);
      a(j, 3 + j) += dt;
      a(j, 6 + j) -= 0.5 * dt * (s0.dq[j] + s1.dq[j]);
    }
    // The angular acceleration's share: int L w' dt over the step as the mean lever times the
    // change of rate (no rate is differentiated).
    const Vec3 rate_change = s1.gyro - s0.gyro;
    a.col(9) += 0.5 * dt * (t0.torque_per_kg + t1.torque_per_kg) + 0.5 * (t0.lever_per_kg + t1.lever_per_kg) * rate_change;
    torque_integral += 0.5 * dt * (t0.torque0 + t1.torque0) + 0.5 * (t0.lever0 + t1.lever0) * rate_change;
    last = t1;
    if (s1.t - start >= window_s - 0.5 * period) {
      close_window(t1);
      a.setZero();
      torque_integral.setZero();
      first = t1;
      start = s1.t;
    }
  }
  if (static_cast<int>(rows.size()) * 3 < 2 * kUnknowns) return std::nullopt;

  Eigen::MatrixXd big(3 * static_cast<Eigen::Index>(rows.size()), kUnknowns);
  Eigen::VectorXd y(big.rows());
  for (std::size_t w = 0; w < rows.size(); ++w) {
    big.middleRows<3>(3 * static_cast<Eigen::Index>(w)) = rows[w];
    y.segment<3>(3 * static_cast<Eigen::Index>(w)) = rhs[w];
  }
  // Columns scaled to unit norm so that the rank test compares like with like.
  Eigen::VectorXd scale(kUnknowns);
  for (int c = 0; c < kUnknowns; ++c) {
    scale[c] = big.col(c).norm();
    if (!(scale[c] > 0)) return std::nullopt;
    big.col(c) /= scale[c];
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(big);
  qr.setThreshold(1e-9);
  if (qr.rank() < kUnknowns) return std::nullopt;
  const Eigen::VectorXd scaled = qr.solve(y);
  const Eigen::VectorXd theta = scaled.cwiseQuotient(scale);

  ArmIdentification out;
  out.stiffness = theta.segment<3>(0);
  out.damping = theta.segment<3>(6);
  for (int j = 0; j < 3; ++j) out.rest[j] = out.stiffness[j] != 0 ? theta[3 + j] / out.stiffness[j] : 0.0;
  out.payload_kg = theta[9];
  out.windows = static_cast<int>(rows.size());
  const Eigen::VectorXd residual = big * scaled - y;
  out.residual_rms = std::sqrt(residual.squaredNorm() / static_cast<double>(y.size()));
  out.momentum_rms = std::sqrt(y.squaredNorm() / static_cast<double>(y.size()));
  return out;
}

}  // namespace zimp
