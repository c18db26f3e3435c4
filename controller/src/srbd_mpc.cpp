#include "zimp/controller/srbd_mpc.hpp"

#include <cmath>

namespace zimp::controller {
namespace {

constexpr double kInf = 1e20;  // Ipopt treats |bound| >= 1e19 as none

}  // namespace

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Mat3 yaw_rotation(double yaw) { return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix(); }

Eigen::VectorXd SrbdState::vector() const {
  Eigen::VectorXd x(kSrbdStates);
  x << position, rpy, velocity, omega;
  return x;
}

SrbdState SrbdState::from_vector(const Eigen::VectorXd& x) {
  return {x.segment<3>(0), x.segment<3>(3), x.segment<3>(6), x.segment<3>(9)};
}

double expected_normal_force(const MpcParams& mpc, const Disturbance& d) {
  // The ground carries the weight minus any upward disturbance; never less than a third of it,
  // so that the rows stay well scaled under a strong upward pull.
  return std::max(mpc.mass * kGravity - d.force.z(), mpc.mass * kGravity / 3);
}

void srbd_force_bounds(const MpcParams& mpc, const Contacts& contact, Eigen::VectorXd& lower, Eigen::VectorXd& upper) {
  lower = Eigen::VectorXd::Zero(kSrbdInputs);
  upper = Eigen::VectorXd::Zero(kSrbdInputs);
  for (int i = 0; i < kNumLegs; ++i) {
    if (!contact[static_cast<std::size_t>(i)]) continue;  // swing foot: force fixed at zero
    const double h = friction_pyramid_coefficient(mpc) * mpc.fz_max;
    lower.segment<3>(3 * i) << -h, -h, mpc.fz_min;
    upper.segment<3>(3 * i) << h, h, mpc.fz_max;
  }
}

double friction_pyramid_coefficient(const MpcParams& mpc) { return mpc.mu / std::sqrt(2.0); }

LinearRows srbd_friction_rows(const MpcParams& mpc, const Contacts& contact) {
  const double mu = friction_pyramid_coefficient(mpc);
  int n = 0;
  for (bool c : contact) n += c ? 4 : 0;
  LinearRows rows{Eigen::MatrixXd::Zero(n, kSrbdStates), Eigen::MatrixXd::Zero(n, kSrbdInputs),
                  Eigen::VectorXd::Constant(n, -kInf), Eigen::VectorXd::Zero(n)};
  int r = 0;
  for (int i = 0; i < kNumLegs; ++i) {
    if (!contact[static_cast<std::size_t>(i)]) continue;
    for (int axis = 0; axis < 2; ++axis) {
      for (double sign : {1.0, -1.0}) {  // +-f_axis - mu fz <= 0
        rows.cu(r, 3 * i + axis) = sign;
        rows.cu(r, 3 * i + 2) = -mu;
        ++r;
      }
    }
  }
  return rows;
}

LinearRows srbd_zmp_rows(const MpcParams& mpc, const Contacts& contact, const Feet& feet, double normal_force) {
  const SupportPolygon poly = support_polygon(feet, contact);
  const auto& v = poly.vertices;
  // Each row: a point a on the boundary and the inward direction n; ZMP . n >= a . n + margin.
  std::vector<std::pair<Vec2, Vec2>> edges;
  if (v.size() == 2) {
    const Vec2 d = (v[1] - v[0]).normalized();
    edges = {{v[0], d}, {v[1], -d}};
  } else if (v.size() >= 3) {
    for (std::size_t j = 0; j < v.size(); ++j) {
      const Vec2 e = (v[(j + 1) % v.size()] - v[j]).normalized();
      edges.push_back({v[j], Vec2(-e.y(), e.x())});  // counter-clockwise: inward is to the left
    }
  }
  const int n = static_cast<int>(edges.size());
  // The ZMP a row's own margin inside the edge (subtracted one term at a time: the goldens' bits).
  const auto inside = [&mpc](double distance) {
    if (mpc.two_leg_phases && mpc.zmp_row_margin_two_leg) return distance - *mpc.zmp_row_margin_two_leg;
    return distance - mpc.zmp_margin - mpc.zmp_backoff;
  };
  LinearRows rows{Eigen::MatrixXd::Zero(n, kSrbdStates), Eigen::MatrixXd::Zero(n, kSrbdInputs),
                  Eigen::VectorXd::Zero(n), Eigen::VectorXd::Constant(n, kInf)};
  for (int r = 0; r < n; ++r) {
    const auto& [a, dir] = edges[static_cast<std::size_t>(r)];
    for (int i = 0; i < kNumLegs; ++i) {
      if (!contact[static_cast<std::size_t>(i)]) continue;
      const Vec2 p = feet[static_cast<std::size_t>(i)].head<2>();
      rows.cu(r, 3 * i + 2) = inside(dir.dot(p - a)) / normal_force;
    }
  }
  return rows;
}

ContinuousModel srbd_continuous_model(const MpcParams& mpc, const SrbdStage& st, const Disturbance& disturbance) {
  const Mat3 rz = yaw_rotation(st.reference.rpy.z());
  const Mat3 inertia_body = mpc.inertia.asDiagonal();
  const Mat3 inertia_inv = (rz * inertia_body * rz.transpose()).inverse();
  ContinuousModel m{Eigen::MatrixXd::Zero(kSrbdStates, kSrbdStates), Eigen::MatrixXd::Zero(kSrbdStates, kSrbdInputs),
                    Eigen::VectorXd::Zero(kSrbdStates)};
  m.a.block<3, 3>(0, 6) = Mat3::Identity();
  m.a.block<3, 3>(3, 9) = rz.transpose();
  for (int i = 0; i < kNumLegs; ++i) {
    if (!st.contact[static_cast<std::size_t>(i)]) continue;
    m.b.block<3, 3>(6, 3 * i) = Mat3::Identity() / mpc.mass;
    m.b.block<3, 3>(9, 3 * i) = inertia_inv * skew(st.feet[static_cast<std::size_t>(i)] - st.com_linearisation);
  }
  m.c.segment<3>(6) = Vec3(0, 0, -kGravity) + disturbance.force / mpc.mass;
  m.c.segment<3>(9) = inertia_inv * disturbance.torque;
  return m;
}

MpcProblem build_srbd_problem(const MpcParams& mpc, const SrbdState& x0, const std::vector<SrbdStage>& stages,
                              const Disturbance& disturbance) {
  MpcProblem prob;
  prob.x0 = x0.vector();
  const double dt = mpc.dt;
  const double fz_nominal = expected_normal_force(mpc, disturbance);
  Eigen::VectorXd q_diag(kSrbdStates);
  q_diag << mpc.w_pos, mpc.w_rpy, mpc.w_vel, mpc.w_omega;

  for (const SrbdStage& st : stages) {
    const ContinuousModel m = srbd_continuous_model(mpc, st, disturbance);
    MpcStage s;
    // A_c^2 = 0, so the exact zero-order-hold discretisation is a second-order Taylor series.
    s.a = Eigen::MatrixXd::Identity(kSrbdStates, kSrbdStates) + m.a * dt;
    s.b = m.b * dt + m.a * m.b * (dt * dt / 2);
    s.c = m.c * dt + m.a * m.c * (dt * dt / 2);
    s.q_diag = q_diag;
    s.x_ref = st.reference.vector();
    s.r_diag = Eigen::VectorXd::Constant(kSrbdInputs, mpc.w_force);
    s.u_ref = Eigen::VectorXd::Zero(kSrbdInputs);
    srbd_force_bounds(mpc, st.contact, s.u_lower, s.u_upper);
    s.hard = srbd_friction_rows(mpc, st.contact);
    s.soft = srbd_zmp_rows(mpc, st.contact, st.feet, fz_nominal);
    s.slack_linear = mpc.slack_linear;
    s.slack_quadratic = mpc.slack_quadratic;
    prob.stages.push_back(std::move(s));
  }
  return prob;
}

Vec2 center_of_pressure(const Eigen::VectorXd& u, const Contacts& contact, const Feet& feet) {
  double fz = 0;
  Vec2 moment = Vec2::Zero();
  for (int i = 0; i < kNumLegs; ++i) {
    if (!contact[static_cast<std::size_t>(i)]) continue;
    const double f = u[3 * i + 2];
    fz += f;
    moment += f * feet[static_cast<std::size_t>(i)].head<2>();
  }
  if (!(fz > 1e-9)) return Vec2::Constant(std::nan(""));
  return moment / fz;
}

double zmp_margin(const Vec2& zmp, const Contacts& contact, const Feet& feet) {
  if (!zmp.allFinite()) return std::nan("");
  return support_polygon_margin(support_polygon(feet, contact), zmp);
}

}  // namespace zimp::controller
