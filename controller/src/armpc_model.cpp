#include "zimp/controller/armpc_model.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include "zimp/core/arm_model.hpp"

namespace zimp::controller {
namespace {

// Rows and columns of the 18 states and of the 9 accelerations the mass matrix relates.
constexpr int kPos = 0, kRpy = 3, kVel = 6, kOmega = 9, kQ = 12, kDq = 15;
constexpr int kAccLin = 0, kAccAng = 3, kAccArm = 6;

using MatArmpc = Eigen::Matrix<double, kArmpcStates, kArmpcStates>;

// T M T' for T = diag(Rz, I, Rz, Rz, I, I) over the 3-blocks (positions, velocities and rates
// are world vectors): block by block, only the turned ones multiplied. As dense 18 x 18 products
// these went through Eigen's blocked GEMM with its packing, twice a node.
MatArmpc turned(const MatArmpc& m, const Mat3& rz) {
  const auto turns = [](int block) { return block == kPos || block == kVel || block == kOmega; };
  MatArmpc out;
  for (int i = 0; i < kArmpcStates; i += 3) {
    for (int j = 0; j < kArmpcStates; j += 3) {
      Mat3 b = m.block<3, 3>(i, j);
      if (turns(i)) b = rz * b;
      if (turns(j)) b = b * rz.transpose();
      out.block<3, 3>(i, j) = b;
    }
  }
  return out;
}

}  // namespace

ArmMassPoints arm_mass_points(const ArmParams& arm, double payload_kg, const Vec3& q) {
  ArmMassPoints m;
  const std::array<ArmPoint, kArmMassPoints> points = arm_points(arm, payload_kg, q);
  for (std::size_t i = 0; i < kArmMassPoints; ++i) {
    m.mass[i] = points[i].mass;
    m.position[i] = points[i].position;
    m.jacobian[i] = points[i].jacobian;
  }
  return m;
}

ArmpcArmTerms armpc_arm_terms(const ArmpcParams& arm, const Vec3& q_bar) {
  ArmpcArmTerms t;
  t.q_bar = q_bar;
  t.points = arm_mass_points(arm.arm, arm.payload_kg, q_bar);
  t.mass = arm_mass_matrix(arm.arm, arm.payload_kg, q_bar);
  t.links = arm_rotational_inertia(arm.arm, q_bar);
  t.gravity_gradient = arm_gravity_torque_gradient(arm.arm, arm.payload_kg, q_bar);
  t.gravity_torque = arm_gravity_torque(arm.arm, arm.payload_kg, q_bar);
  t.ee_jacobian = arm_ee_jacobian(arm.arm, q_bar);
  t.end_effector = arm_forward_kinematics(arm.arm, q_bar).end_effector;
  return t;
}

ContinuousModel armpc_continuous_model(const MpcParams& mpc, const ArmpcParams& arm, const SrbdStage& st, const Vec3& q_bar,
                                       const Vec3& ee_force) {
  return armpc_continuous_model(mpc, arm, armpc_arm_terms(arm, q_bar), st, ee_force);
}

ContinuousModel armpc_continuous_model(const MpcParams& mpc, const ArmpcParams& arm, const ArmpcArmTerms& terms,
                                       const SrbdStage& st, const Vec3& ee_force) {
  const Vec3& q_bar = terms.q_bar;
  const Mat3 rz = yaw_rotation(st.reference.rpy.z());
  const Mat3 inertia_body = mpc.inertia.asDiagonal();
  const Mat3 inertia_world = rz * inertia_body * rz.transpose();
  const ArmMassPoints& pts = terms.points;
  const double arm_mass = pts.mass[0] + pts.mass[1] + pts.mass[2] + pts.mass[3];
  const double total_mass = mpc.mass + arm_mass;
  const Vec3 gravity(0, 0, -kGravity);

  // The 9 x 9 mass matrix over (v', w', q'') and the terms of the right-hand side.
  Eigen::Matrix<double, 9, 9> mass = Eigen::Matrix<double, 9, 9>::Zero();
  Mat3 h_transpose = Mat3::Zero();  // sum m_i J_i (base frame)
  Vec3 gravity_moment = Vec3::Zero();  // sum l_i x m_i g at q_bar
  mass.block<3, 3>(kAccLin, kAccLin) = total_mass * Mat3::Identity();
  mass.block<3, 3>(kAccAng, kAccAng) = inertia_world;
  mass.block<3, 3>(kAccArm, kAccArm) = terms.mass;
  for (std::size_t i = 0; i < kArmMassPoints; ++i) {
    const double m = pts.mass[i];
    const Mat3 l = skew(rz * (pts.position[i] - mpc.com_offset));
    const Mat3 rj = rz * pts.jacobian[i];
    mass.block<3, 3>(kAccLin, kAccAng) -= m * l;
    mass.block<3, 3>(kAccAng, kAccLin) += m * l;
    mass.block<3, 3>(kAccAng, kAccAng) += m * l * l.transpose();
    mass.block<3, 3>(kAccAng, kAccArm) += m * l * rj;
    mass.block<3, 3>(kAccArm, kAccAng) -= m * rj.transpose() * l;
    h_transpose += m * pts.jacobian[i];
    gravity_moment += m * l * gravity;
  }
  // The links' own rotational inertia: their angular momentum I w + I J_w dq (base frame) turns
  // with the base (about 2 % of the yaw joint's coupling to a yawing base on the lab's arm).
  const ArmRotationalInertia& links = terms.links;
  mass.block<3, 3>(kAccAng, kAccAng) += rz * links.total * rz.transpose();
  mass.block<3, 3>(kAccAng, kAccArm) += rz * links.joint_map;
  mass.block<3, 3>(kAccArm, kAccAng) += links.joint_map.transpose() * rz.transpose();
  mass.block<3, 3>(kAccLin, kAccArm) = rz * h_transpose;
  mass.block<3, 3>(kAccArm, kAccLin) = h_transpose.transpose() * rz.transpose();

  // Right-hand side = F_x x + F_u u + F_0 (18 states, 12 forces).
  Eigen::Matrix<double, 9, kArmpcStates> f_x = Eigen::Matrix<double, 9, kArmpcStates>::Zero();
  Eigen::Matrix<double, 9, kSrbdInputs> f_u = Eigen::Matrix<double, 9, kSrbdInputs>::Zero();
  Eigen::Matrix<double, 9, 1> f_0 = Eigen::Matrix<double, 9, 1>::Zero();
  // tau_g(q) ~ tau_g(q_bar) + G (q - q_bar): gravity softens (or stiffens) the springs.
  const Mat3 springs = arm.springs.stiffness.asDiagonal();
  const Mat3& gravity_gradient = terms.gravity_gradient;
  const Vec3& gravity_torque = terms.gravity_torque;
  const Mat3& ee_jacobian = terms.ee_jacobian;
  const Vec3 ee_lever = rz * (terms.end_effector - mpc.com_offset);
  // The load's shift moves its weight's moment: d(sum l_i x m_i g) = -[g]x R H' dq.
  f_x.block<3, 3>(kAccAng, kQ) = -skew(gravity) * rz * h_transpose;
  f_x.block<3, 3>(kAccArm, kQ) = gravity_gradient - springs;
  f_x.block<3, 3>(kAccArm, kDq) = -Mat3(arm.springs.damping.asDiagonal());
  // A tilted base tilts gravity in the arm's frame: tau_g = H (R' g) ~ H (g + g x delta) for roll
  // and pitch delta, so the joints feel H [g]x delta (on the yaw joint the payload's lateral weight
  // when the base rolls: 5.3 N m/rad with 2 kg, the size of its spring).
  f_x.block<3, 3>(kAccArm, kRpy) = h_transpose.transpose() * skew(gravity);
  for (int j = 0; j < kNumLegs; ++j) {
    if (!st.contact[static_cast<std::size_t>(j)]) continue;
    f_u.block<3, 3>(kAccLin, 3 * j) = Mat3::Identity();
    f_u.block<3, 3>(kAccAng, 3 * j) = skew(st.feet[static_cast<std::size_t>(j)] - st.com_linearisation);
  }
  f_0.segment<3>(kAccLin) = total_mass * gravity + ee_force;
  f_0.segment<3>(kAccAng) = gravity_moment + ee_lever.cross(ee_force) + skew(gravity) * rz * h_transpose * q_bar;
  f_0.segment<3>(kAccArm) = springs * arm.springs.rest + gravity_torque - gravity_gradient * q_bar +
                            ee_jacobian.transpose() * rz.transpose() * ee_force;

  const Eigen::PartialPivLU<Eigen::Matrix<double, 9, 9>> lu(mass);
  const Eigen::Matrix<double, 9, kArmpcStates> acc_x = lu.solve(f_x);
  const Eigen::Matrix<double, 9, kSrbdInputs> acc_u = lu.solve(f_u);
  const Eigen::Matrix<double, 9, 1> acc_0 = lu.solve(f_0);

  ContinuousModel m{Eigen::MatrixXd::Zero(kArmpcStates, kArmpcStates), Eigen::MatrixXd::Zero(kArmpcStates, kSrbdInputs),
                    Eigen::VectorXd::Zero(kArmpcStates)};
  m.a.block<3, 3>(kPos, kVel) = Mat3::Identity();
  m.a.block<3, 3>(kRpy, kOmega) = rz.transpose();
  m.a.block<3, 3>(kQ, kDq) = Mat3::Identity();
  for (const auto& [row, acc] : {std::pair{kVel, kAccLin}, std::pair{kOmega, kAccAng}, std::pair{kDq, kAccArm}}) {
    m.a.middleRows(row, 3) = acc_x.middleRows(acc, 3);
    m.b.middleRows(row, 3) = acc_u.middleRows(acc, 3);
    m.c.segment(row, 3) = acc_0.segment(acc, 3);
  }
  return m;
}

MpcProblem build_armpc_problem(const MpcParams& mpc, const ArmpcParams& arm, const SrbdState& x0, const ArmJointState& arm0,
                               const std::vector<SrbdStage>& stages, const Vec3& ee_force) {
  // Rows, bounds and the base's costs as the SRBD has them; the whole weight on the ground.
  Disturbance load;
  load.force = ee_force - Vec3(0, 0, (arm.arm.mass() + arm.payload_kg) * kGravity);
  MpcProblem prob = build_srbd_problem(mpc, x0, stages, load);
  prob.x0.conservativeResize(kArmpcStates);
  prob.x0.segment<3>(kQ) = arm0.q;
  prob.x0.segment<3>(kDq) = arm0.dq;

  // The model turns with the node's yaw: A_c(yaw) = T A_c(0) T' for T = diag(Rz, I, Rz, Rz, I, I)
  // (positions, velocities and rates are world vectors, gravity is vertical), so one
  // exp([A_c I; 0 0] dt) at yaw 0 serves every node: Phi(yaw) = T Phi(0) T', Gamma likewise.
  SrbdStage level = stages.front();
  level.reference.rpy.z() = 0.0;
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(2 * kArmpcStates, 2 * kArmpcStates);
  const ArmpcArmTerms terms = armpc_arm_terms(arm, arm0.q);  // every node's
  big.topLeftCorner(kArmpcStates, kArmpcStates) = armpc_continuous_model(mpc, arm, terms, level, ee_force).a * mpc.dt;
  big.topRightCorner(kArmpcStates, kArmpcStates) = Eigen::MatrixXd::Identity(kArmpcStates, kArmpcStates) * mpc.dt;
  const Eigen::MatrixXd e = big.exp();
  const MatArmpc phi_level = e.topLeftCorner(kArmpcStates, kArmpcStates);
  const MatArmpc gamma_level = e.topRightCorner(kArmpcStates, kArmpcStates);
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const SrbdStage& st = stages[k];
    const ContinuousModel c = armpc_continuous_model(mpc, arm, terms, st, ee_force);
    const Mat3 rz = yaw_rotation(st.reference.rpy.z());
    const MatArmpc gamma = turned(gamma_level, rz);
    const Eigen::Matrix<double, kArmpcStates, kSrbdInputs> b_c = c.b;
    const Eigen::Matrix<double, kArmpcStates, 1> c_c = c.c;
    MpcStage& s = prob.stages[k];
    s.a = turned(phi_level, rz);
    s.b = gamma * b_c;
    s.c = gamma * c_c;
    s.q_diag.conservativeResize(kArmpcStates);
    s.q_diag.segment<3>(kQ) = arm.w_joint;
    s.q_diag.segment<3>(kDq) = arm.w_joint_rate;
    s.x_ref.conservativeResize(kArmpcStates);
    s.x_ref.segment<3>(kQ) = arm.rest_pose;
    s.x_ref.segment<3>(kDq).setZero();
    for (LinearRows* rows : {&s.hard, &s.soft}) {
      rows->cx.conservativeResize(Eigen::NoChange, kArmpcStates);
      rows->cx.rightCols(6).setZero();
    }
  }
  return prob;
}

void add_end_effector_cost(MpcProblem& prob, const MpcParams& mpc, const ArmpcParams& arm, const ArmJointState& arm0,
                           const std::vector<SrbdStage>& stages, const EndEffectorTarget& target) {
  const Vec3 v = arm_forward_kinematics(arm.arm, arm0.q).end_effector - mpc.com_offset;  // base frame, from the CoM
  const Mat3 j = arm_ee_jacobian(arm.arm, arm0.q);
  for (std::size_t k = 0; k < stages.size() && k < prob.stages.size(); ++k) {
    const double yaw = stages[k].reference.rpy.z();
    const Mat3 rz = yaw_rotation(yaw);
    MpcStage& s = prob.stages[k];
    s.y_map = Eigen::MatrixXd::Zero(3, kArmpcStates);
    s.y_map.block<3, 3>(0, kPos) = Mat3::Identity();
    s.y_map.block<3, 3>(0, kRpy) = -rz * skew(v);  // theta x v = -v x theta
    s.y_map.block<3, 3>(0, kQ) = rz * j;
    // e = Y x + e0; the yaw enters as its difference from the node's.
    const Vec3 e0 = rz * v + rz * skew(v) * Vec3(0, 0, yaw) - rz * j * arm0.q;
    const double ahead = std::min(static_cast<double>(k + 1) * mpc.dt, arm.ee_lookahead_s);
    s.y_ref = target.position + ahead * target.velocity - e0;
    s.y_weight = arm.w_ee;
    s.q_diag.segment<3>(kPos) = arm.ee_w_base_position;
    s.q_diag.segment<3>(kRpy) = arm.ee_w_base_rpy;
  }
}

}  // namespace zimp::controller
