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
  Mat3 mass0, mass_per_kg;          // M
  Vec3 mass_rate0, mass_rate_per_kg;  // (dM/dt) dq: what the velocity form has beside the momentum form's term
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
  t.mass0 = arm_mass_matrix(arm, 0.0, s.q);
  t.mass_per_kg = arm_mass_matrix(arm, 1.0, s.q) - t.mass0;
  t.momentum0 = t.mass0 * s.dq;
  t.momentum_per_kg = t.mass_per_kg * s.dq;
  constexpr double e = 1e-6;  // central differences along dq, as arm_model's for the momentum term
  const auto mass_rate = [&](double kg) {
    return Vec3((arm_mass_matrix(arm, kg, s.q + e * s.dq) - arm_mass_matrix(arm, kg, s.q - e * s.dq)) / (2 * e) * s.dq);
  };
  t.mass_rate0 = mass_rate(0.0);
  t.mass_rate_per_kg = mass_rate(1.0) - t.mass_rate0;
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

// One step's momentum balance: rows theta = rhs.
struct StepBalance {
  double t = 0.0;          // the step's middle
  bool after_gap = false;  // the step spans a gap in the samples
  Eigen::Matrix<double, 3, kUnknowns> rows = Eigen::Matrix<double, 3, kUnknowns>::Zero();
  Vec3 rhs = Vec3::Zero();
};

// A sample's arm state under another sample's IMU reading.
ArmSample with_imu_of(ArmSample s, const ArmSample& reading) {
  s.specific_force = reading.specific_force;
  s.gyro = reading.gyro;
  return s;
}

// A sample's arm state and rate under another sample's accelerometer reading.
ArmSample with_specific_force_of(ArmSample s, const ArmSample& reading) {
  s.specific_force = reading.specific_force;
  return s;
}

}  // namespace

std::optional<ArmIdentification> identify_arm(const ArmParams& geometry, const std::vector<ArmSample>& samples,
                                              double window_s, StepRule rule) {
  if (samples.size() < 2 || !(window_s > 0)) return std::nullopt;
  double period = samples[1].t - samples[0].t;
  for (std::size_t i = 1; i < samples.size(); ++i) period = std::min(period, samples[i].t - samples[i - 1].t);
  if (!(period > 0)) return std::nullopt;

  // Each step between two samples is one momentum balance, three rows over the unknowns. The
  // columns: -q (stiffness) and 1 (stiffness x rest) times the step's length, minus the change of
  // position (the dampers' integral), the payload's torque per kg less its share of the momentum's
  // change (M dq's for the continuous rules, M (dq1 - dq0) for EulerStep); the torque and momentum
  // change without the payload go to the right-hand side. The angular acceleration's share is the
  // lever times the change of rate (no rate is differentiated). EulerStep's opening-state velocity
  // terms (C dq, dM/dt dq, the Coriolis force of the base's rate) keep the encoders' velocity: the
  // one from positions is the noisier of the two inside a product of velocities.
  const bool euler = rule == StepRule::EulerStep;
  // The joints' velocity over each step from their positions (the encoders' own velocity is the
  // noisier signal): the damper's integral over a step is the change of position whatever the
  // rule, and the plant's Euler step advances the positions by the new velocity, so its new
  // velocity is the change of position over the step. The first sample and one after a gap have
  // only their own velocity.
  std::vector<Vec3> step_velocity(samples.size());
  step_velocity[0] = samples[0].dq;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const double dt = samples[i].t - samples[i - 1].t;
    step_velocity[i] = dt > 4 * period ? samples[i].dq : Vec3((samples[i].q - samples[i - 1].q) / dt);
  }
  std::vector<StepBalance> steps;
  steps.reserve(samples.size());
  SampleTerms last = terms_at(geometry, samples[0]);
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const ArmSample& s0 = samples[i - 1];
    const ArmSample& s1 = samples[i];
    const SampleTerms t1 = terms_at(geometry, s1);
    // The step's opening state under the IMU reading that stands for the step.
    SampleTerms t0 = last;
    if (rule == StepRule::HeldBase) t0 = terms_at(geometry, with_imu_of(s0, s1));
    if (rule == StepRule::EulerStep) t0 = terms_at(geometry, with_specific_force_of(s0, s1));
    const double dt = s1.t - s0.t;
    StepBalance b;
    b.t = 0.5 * (s0.t + s1.t);
    b.after_gap = dt > 4 * period;  // what happened in it is unknown
    const Vec3 rate_change = s1.gyro - s0.gyro;
    const Vec3 spring_q = euler ? s0.q : Vec3(0.5 * (s0.q + s1.q));
    for (int j = 0; j < 3; ++j) {
      b.rows(j, j) = -dt * spring_q[j];
      b.rows(j, 3 + j) = dt;
      b.rows(j, 6 + j) = -dt * step_velocity[i][j];
    }
    if (euler) {  // M(q) (dq1 - dq0) = dt (forces at the opening state, the dampers' at the closing velocity)
      const Vec3 velocity_change = step_velocity[i] - step_velocity[i - 1];
      b.rows.col(9) = dt * (t0.torque_per_kg - t0.mass_rate_per_kg) + t0.lever_per_kg * rate_change - t0.mass_per_kg * velocity_change;
      b.rhs = t0.mass0 * velocity_change - dt * (t0.torque0 - t0.mass_rate0) - t0.lever0 * rate_change;
    } else {  // the change of M dq, the torques as trapezoids between the two ends
      b.rows.col(9) = 0.5 * dt * (t0.torque_per_kg + t1.torque_per_kg) + 0.5 * (t0.lever_per_kg + t1.lever_per_kg) * rate_change -
                      (t1.momentum_per_kg - last.momentum_per_kg);
      b.rhs = t1.momentum0 - last.momentum0 - 0.5 * dt * (t0.torque0 + t1.torque0) - 0.5 * (t0.lever0 + t1.lever0) * rate_change;
    }
    steps.push_back(b);
    last = t1;
  }

  // Windows of window_s, one every half window, each the sum of its steps' balances under a Hann
  // weight (a modulating function): the weight is zero at the window's ends, so the noise of a
  // single sample's velocity does not enter a window's momentum change whole, as it would between
  // two end samples; each sample's share is the weight's change across it. With the half-window
  // offsets the weights of every step of a run of samples add to one, but in its first half window
  // and after its last whole window. A gap ends the windows before it.
  std::vector<Eigen::Matrix<double, 3, kUnknowns>> rows;
  std::vector<Vec3> rhs;
  std::size_t segment_begin = 0;
  while (segment_begin < steps.size()) {
    std::size_t segment_end = segment_begin + 1;
    while (segment_end < steps.size() && !steps[segment_end].after_gap) ++segment_end;
    if (steps[segment_begin].after_gap) ++segment_begin;  // the step across the gap itself
    if (segment_begin < segment_end) {
      const double t_first = steps[segment_begin].t - 0.5 * period;
      const double t_last = steps[segment_end - 1].t + 0.5 * period;
      std::size_t first_in_window = segment_begin;  // the steps are in time order: windows move forward
      for (double start = t_first; start + window_s <= t_last + 0.5 * period; start += 0.5 * window_s) {
        while (first_in_window < segment_end && steps[first_in_window].t <= start) ++first_in_window;
        Eigen::Matrix<double, 3, kUnknowns> a = Eigen::Matrix<double, 3, kUnknowns>::Zero();
        Vec3 b = Vec3::Zero();
        double weight = 0.0;
        for (std::size_t k = first_in_window; k < segment_end && steps[k].t < start + window_s; ++k) {
          const double w = std::pow(std::sin(M_PI * (steps[k].t - start) / window_s), 2);
          a += w * steps[k].rows;
          b += w * steps[k].rhs;
          weight += w;
        }
        if (!(weight > 0.0)) continue;  // a window shorter than a step holds none
        rows.push_back(a);
        rhs.push_back(b);
      }
    }
    segment_begin = segment_end;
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
