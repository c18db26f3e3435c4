#include "zimp/deploy/state_estimator.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "finite.hpp"
#include "zimp/core/config.hpp"
#include "zimp/core/leg_kinematics.hpp"

namespace zimp::deploy {
namespace {

bool usable(const EstimatorState& s, const aliengo_state_t& m) {
  if (!all_finite(m.imu_orientation, 4) || !all_finite(m.imu_gyro, 3) || !all_finite(m.imu_accel, 3) || !all_finite(m.q, 12) ||
      !all_finite(m.dq, 12) || !all_finite(m.foot_force, 4)) {
    return false;
  }
  const double norm = std::sqrt(m.imu_orientation[0] * m.imu_orientation[0] + m.imu_orientation[1] * m.imu_orientation[1] +
                                m.imu_orientation[2] * m.imu_orientation[2] + m.imu_orientation[3] * m.imu_orientation[3]);
  if (std::abs(norm - 1.0) > 1e-3) return false;
  return !s.running || m.utime > s.last_utime;
}

Mat3 imu_rotation(const aliengo_state_t& m) {
  return Quat(m.imu_orientation[0], m.imu_orientation[1], m.imu_orientation[2], m.imu_orientation[3]).normalized().toRotationMatrix();
}

Vec3 leg_q(int leg, const double* v) { return {v[3 * leg], v[3 * leg + 1], v[3 * leg + 2]}; }

}  // namespace

EstimatorParams parse_estimator_config(const std::string& yaml_text, const std::string& source, const RobotParams& robot) {
  const ConfigReader root(yaml_text, source);
  const ConfigReader e = root.child("estimator");
  EstimatorParams p;
  p.robot = robot;
  p.contact_force_n = e.positive("contact_force_n");
  p.accel_noise = e.positive("accel_noise");
  p.position_noise = e.positive("position_noise");
  p.stance_foot_noise = e.positive("stance_foot_noise");
  p.swing_foot_noise = e.positive("swing_foot_noise");
  p.kinematics_noise = e.positive("kinematics_noise");
  p.foot_velocity_noise = e.positive("foot_velocity_noise");
  p.foot_height_noise = e.positive("foot_height_noise");
  p.ground_height = e.number("ground_height");
  root.reject_unknown_keys();
  return p;
}

std::optional<EstimatorOutput> estimator_step(const EstimatorParams& p, EstimatorState& s, const aliengo_state_t& m,
                                              const Vec3& start_position) {
  if (!usable(s, m)) {
    s.running = false;
    return std::nullopt;
  }
  const Mat3 rotation = imu_rotation(m);
  const Vec3 gyro(m.imu_gyro[0], m.imu_gyro[1], m.imu_gyro[2]);
  std::array<bool, kNumLegs> contact{};
  std::array<Vec3, kNumLegs> foot_base{}, foot_velocity_base{};  // relative to the base, base frame
  int in_contact = 0;
  for (int l = 0; l < kNumLegs; ++l) {
    const auto leg = static_cast<Leg>(l);
    const Vec3 q = leg_q(l, m.q), dq = leg_q(l, m.dq);
    foot_base[l] = leg_foot_position(p.robot, leg, q);
    foot_velocity_base[l] = leg_foot_jacobian(p.robot, leg, q) * dq + gyro.cross(foot_base[l]);
    contact[l] = m.foot_force[l] > p.contact_force_n;
    in_contact += contact[l] ? 1 : 0;
  }

  if (!s.running) {
    // The base above the feet on the ground (or at the standing height without any), at rest.
    double z = 0.0;
    int n = 0;
    for (int l = 0; l < kNumLegs; ++l) {
      if (contact[l]) {
        z += p.ground_height + p.robot.foot_radius - (rotation * foot_base[l]).z();
        ++n;
      }
    }
    s.x.setZero();
    s.x.segment<3>(0) = Vec3(start_position.x(), start_position.y(), n > 0 ? z / n : start_position.z());
    for (int l = 0; l < kNumLegs; ++l) s.x.segment<3>(6 + 3 * l) = s.x.segment<3>(0) + rotation * foot_base[l];
    s.covariance = EstimatorMatrix::Identity() * 1e-4;
    s.covariance.block<3, 3>(3, 3) = Mat3::Identity() * 1e-2;
    s.running = true;
    s.last_utime = m.utime;
  } else {
    const double dt = 1e-6 * static_cast<double>(m.utime - s.last_utime);
    s.last_utime = m.utime;
    const Vec3 accel_world = rotation * Vec3(m.imu_accel[0], m.imu_accel[1], m.imu_accel[2]) + Vec3(0, 0, -kGravity);
    // Prediction: p += v dt + a dt^2 / 2, v += a dt, the feet stay.
    EstimatorMatrix a = EstimatorMatrix::Identity();
    a.block<3, 3>(0, 3) = Mat3::Identity() * dt;
    s.x = a * s.x;
    s.x.segment<3>(0) += 0.5 * dt * dt * accel_world;
    s.x.segment<3>(3) += dt * accel_world;
    EstimatorVector q_diag;
    q_diag.segment<3>(0).setConstant(p.position_noise * p.position_noise * dt);
    q_diag.segment<3>(3).setConstant(p.accel_noise * p.accel_noise * dt);
    for (int l = 0; l < kNumLegs; ++l) {
      const double noise = contact[l] ? p.stance_foot_noise : p.swing_foot_noise;
      q_diag.segment<3>(6 + 3 * l).setConstant(noise * noise * dt);
    }
    s.covariance = a * s.covariance * a.transpose();
    s.covariance.diagonal() += q_diag;

    // Update with the feet in contact: 7 rows each (position relative to the base, velocity, height).
    if (in_contact > 0) {
      const int rows = 7 * in_contact;
      Eigen::MatrixXd h = Eigen::MatrixXd::Zero(rows, 18);
      Eigen::VectorXd innovation(rows), r_diag(rows);
      int row = 0;
      for (int l = 0; l < kNumLegs; ++l) {
        if (!contact[l]) continue;
        const int f = 6 + 3 * l;
        h.block<3, 3>(row, f) = Mat3::Identity();  // foot - base = R r
        h.block<3, 3>(row, 0) = -Mat3::Identity();
        innovation.segment<3>(row) = rotation * foot_base[l] - (s.x.segment<3>(f) - s.x.segment<3>(0));
        r_diag.segment<3>(row).setConstant(p.kinematics_noise * p.kinematics_noise);
        h.block<3, 3>(row + 3, 3) = -Mat3::Identity();  // -v = R (J dq + w x r)
        innovation.segment<3>(row + 3) = rotation * foot_velocity_base[l] + s.x.segment<3>(3);
        r_diag.segment<3>(row + 3).setConstant(p.foot_velocity_noise * p.foot_velocity_noise);
        h(row + 6, f + 2) = 1.0;  // the foot's centre a radius above the ground
        innovation(row + 6) = p.ground_height + p.robot.foot_radius - s.x(f + 2);
        r_diag(row + 6) = p.foot_height_noise * p.foot_height_noise;
        row += 7;
      }
      const Eigen::MatrixXd ph = s.covariance * h.transpose();
      Eigen::MatrixXd innovation_cov = h * ph;
      innovation_cov.diagonal() += r_diag;
      const Eigen::LDLT<Eigen::MatrixXd> ldlt(innovation_cov);
      s.x += ph * ldlt.solve(innovation);
      s.covariance -= ph * ldlt.solve(ph.transpose());
      s.covariance = 0.5 * (s.covariance + s.covariance.transpose()).eval();
    }
  }
  EstimatorOutput out;
  out.position = s.x.segment<3>(0);
  out.velocity = s.x.segment<3>(3);
  out.position_std = s.covariance.diagonal().segment<3>(0).cwiseSqrt();
  out.feet_in_contact = in_contact;
  return out;
}

aliengo_state_t with_estimate(const aliengo_state_t& sensors, const EstimatorOutput& e) {
  aliengo_state_t s = sensors;
  s.base_source = aliengo_state_t::BASE_FROM_ESTIMATOR;
  for (int i = 0; i < 3; ++i) {
    s.base_position[i] = e.position[i];
    s.base_linear_velocity[i] = e.velocity[i];
    s.base_angular_velocity[i] = sensors.imu_gyro[i];
  }
  for (int i = 0; i < 4; ++i) s.base_orientation[i] = sensors.imu_orientation[i];
  return s;
}

}  // namespace zimp::deploy
