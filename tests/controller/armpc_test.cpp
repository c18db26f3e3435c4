// The ARMPC's prediction model (armpc_model.hpp): its arm against core's arm model, its
// equilibrium, its momentum balance, its discretisation, and its problem solved by both solvers.
#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "../core/test_configs.hpp"
#include "controller_fixtures.hpp"
#include "mpc_fixtures.hpp"
#include "zimp/controller/armpc_model.hpp"
#include "zimp/controller/ipopt_solver.hpp"
#include "zimp/controller/structured_solver.hpp"
#include "zimp/core/arm_model.hpp"
#include "zimp/core/arm_modes.hpp"
#include "zimp/core/whole_body.hpp"

namespace zimp::controller {
namespace {

class Armpc : public ::testing::Test {
 protected:
  ControllerParams p = load_controller_params(test::stock_config("controller_armpc.yaml"));
  SrbdStage standing;
  void SetUp() override {
    standing.feet = {Vec3(0.24, -0.134, 0), Vec3(0.24, 0.134, 0), Vec3(-0.24, -0.134, 0), Vec3(-0.24, 0.134, 0)};
    standing.reference.position = Vec3(0, 0, 0.35);
    standing.com_linearisation = Vec3(0, 0, 0.35);
  }
  // Accelerations (v', w', q'') of the continuous model at state x and forces u.
  Eigen::VectorXd rates(const ContinuousModel& m, const Eigen::VectorXd& x, const Eigen::VectorXd& u) const {
    return m.a * x + m.b * u + m.c;
  }
  Eigen::VectorXd state_at(const Vec3& q, const Vec3& dq) const {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(kArmpcStates);
    x.segment<3>(0) = standing.com_linearisation;
    x.segment<3>(12) = q;
    x.segment<3>(15) = dq;
    return x;
  }
};

TEST_F(Armpc, ConfigSelectsTheModelAndTheRegimesSprings) {
  EXPECT_EQ(p.mpc.model, MpcModel::Armpc);
  EXPECT_EQ(load_controller_params(test::stock_config("controller.yaml")).mpc.model, MpcModel::Srbd);
  const ArmSetup setup = make_arm_setup(p.armpc.arm, 2.0, ArmRegime::CD);
  EXPECT_EQ(p.armpc.payload_kg, 2.0);
  EXPECT_EQ(p.armpc.springs.stiffness, setup.springs.stiffness);
  EXPECT_EQ(p.armpc.springs.damping, setup.springs.damping);
  EXPECT_EQ(p.armpc.rest_pose, setup.q_nominal);
}

TEST_F(Armpc, MassPointsAreCoresArm) {
  const Vec3 q(0.1, -0.2, 0.3);
  const ArmMassPoints pts = arm_mass_points(p.armpc.arm, 2.0, q);
  Vec3 gravity_torque = Vec3::Zero(), com = Vec3::Zero();
  double mass = 0;
  for (std::size_t i = 0; i < kArmMassPoints; ++i) {
    gravity_torque += pts.jacobian[i].transpose() * pts.mass[i] * Vec3(0, 0, -kGravity);
    com += pts.mass[i] * pts.position[i];
    mass += pts.mass[i];
  }
  EXPECT_NEAR((gravity_torque - arm_gravity_torque(p.armpc.arm, 2.0, q)).norm(), 0.0, 1e-8);
  const MassPoint core = arm_com_base(p.armpc.arm, 2.0, q);
  EXPECT_NEAR(mass, core.mass, 1e-12);
  EXPECT_NEAR((com / mass - core.com).norm(), 0.0, 1e-12);
  // The payload point moves as the payload body does (on the stock arm 0.01 m below the end-effector).
  for (int j = 0; j < 3; ++j) {
    Vec3 h = Vec3::Zero();
    h[j] = 1e-6;
    const Vec3 rate = (arm_forward_kinematics(p.armpc.arm, q + h).payload - arm_forward_kinematics(p.armpc.arm, q - h).payload) / 2e-6;
    EXPECT_NEAR((pts.jacobian[kPayloadPoint].col(j) - rate).norm(), 0.0, 1e-8) << "joint " << j;
  }
}

TEST_F(Armpc, ArmAtRestOnABalancedStanceDoesNotMove) {
  // The rest pose is the equilibrium of springs and gravity: with ground forces that hold the
  // whole system still, nothing accelerates, the arm's joints included.
  const Vec3 q = p.armpc.rest_pose;
  const ContinuousModel m = armpc_continuous_model(p.mpc, p.armpc, standing, q, Vec3::Zero());
  const Eigen::VectorXd x = state_at(q, Vec3::Zero());
  // Forces that zero the base's accelerations (least squares over the 12 forces).
  const Eigen::VectorXd drift = m.a * x + m.c;
  Eigen::MatrixXd base_rows(6, kSrbdInputs);
  base_rows << m.b.middleRows(6, 3), m.b.middleRows(9, 3);
  Eigen::VectorXd base_drift(6);
  base_drift << drift.segment<3>(6), drift.segment<3>(9);
  const Eigen::VectorXd u = base_rows.completeOrthogonalDecomposition().solve(-base_drift);
  const Eigen::VectorXd r = rates(m, x, u);
  EXPECT_LT(r.segment<3>(6).norm(), 1e-9);
  EXPECT_LT(r.segment<3>(9).norm(), 1e-9);
  EXPECT_LT(r.segment<3>(15).norm(), 1e-9) << "the arm at rest accelerates";
  // The ground then carries everything: robot, arm and payload.
  double fz = 0;
  for (int i = 0; i < 4; ++i) fz += u[3 * i + 2];
  EXPECT_NEAR(fz, (p.mpc.mass + p.armpc.arm.mass() + 2.0) * kGravity, 1e-6);
}

TEST_F(Armpc, LinearMomentumAndTheArmsJointsBalance) {
  // Any state and forces: the rates satisfy the model's own equations of motion, the linear
  // momentum of robot and arm and the arm's joint torques (what the coupling must respect).
  const Vec3 q = p.armpc.rest_pose + Vec3(0.05, -0.04, 0.03), dq(0.2, -0.1, 0.3);
  const Vec3 ee_force(5.0, -3.0, 2.0);
  const ContinuousModel m = armpc_continuous_model(p.mpc, p.armpc, standing, q, ee_force);
  Eigen::VectorXd u(12);
  u << 10, 5, 70, -4, 3, 80, 2, -6, 75, 1, 1, 65;
  const Eigen::VectorXd r = rates(m, state_at(q, dq), u);
  const Vec3 v_dot = r.segment<3>(6), w_dot = r.segment<3>(9), q_ddot = r.segment<3>(15);
  const ArmMassPoints pts = arm_mass_points(p.armpc.arm, 2.0, q);
  Vec3 momentum_rate = p.mpc.mass * v_dot;
  Eigen::Matrix<double, 3, 1> generalized_inertial = arm_mass_matrix(p.armpc.arm, 2.0, q) * q_ddot;
  for (std::size_t i = 0; i < kArmMassPoints; ++i) {
    const Vec3 lever = pts.position[i] - p.mpc.com_offset;
    const Vec3 frame_acc = v_dot + w_dot.cross(lever);  // the base's share of the point's acceleration
    momentum_rate += pts.mass[i] * (frame_acc + pts.jacobian[i] * q_ddot);
    generalized_inertial += pts.jacobian[i].transpose() * pts.mass[i] * frame_acc;
  }
  // The links' own rotational inertia turns with the base (core's arm_rotational_inertia).
  const ArmRotationalInertia links = arm_rotational_inertia(p.armpc.arm, q);
  generalized_inertial += links.joint_map.transpose() * w_dot;
  // Angular momentum about the robot's CoM: I w' + sum l_i x m_i a_i + the links' I_i w_i' = the
  // ground's, the arm's weight's and the end-effector force's moments.
  Vec3 angular_rate = p.mpc.inertia.asDiagonal() * w_dot + links.total * w_dot + links.joint_map * q_ddot, moments = Vec3::Zero();
  for (std::size_t i = 0; i < kArmMassPoints; ++i) {
    const Vec3 lever = pts.position[i] - p.mpc.com_offset;
    const Vec3 acc = v_dot + w_dot.cross(lever) + pts.jacobian[i] * q_ddot;
    angular_rate += lever.cross(pts.mass[i] * acc);
    moments += lever.cross(pts.mass[i] * Vec3(0, 0, -kGravity));
  }
  for (int i = 0; i < 4; ++i) moments += (standing.feet[static_cast<std::size_t>(i)] - standing.com_linearisation).cross(Vec3(u.segment<3>(3 * i)));
  moments += (arm_forward_kinematics(p.armpc.arm, q).end_effector - p.mpc.com_offset).cross(ee_force);  // applied at the end-effector
  EXPECT_NEAR((angular_rate - moments).norm(), 0.0, 1e-8);

  Vec3 ground = Vec3::Zero();
  for (int i = 0; i < 4; ++i) ground += u.segment<3>(3 * i);
  const double total = p.mpc.mass + p.armpc.arm.mass() + 2.0;
  EXPECT_NEAR((momentum_rate - (ground + total * Vec3(0, 0, -kGravity) + ee_force)).norm(), 0.0, 1e-9);
  const Vec3 joint_torque = arm_spring_damper_torque(p.armpc.springs, q, dq) + arm_gravity_torque(p.armpc.arm, 2.0, q) +
                            arm_ee_jacobian(p.armpc.arm, q).transpose() * ee_force;
  // (linearised at q itself: the gravity term is exact here)
  EXPECT_NEAR((generalized_inertial - joint_torque).norm(), 0.0, 1e-8);
}

// A rolled and pitched base tilts gravity in the arm's frame: the joints' accelerations carry
// core's gravity torque in the tilted field (to first order in the angles), the yaw joint included
// (with the base level nothing about the vertical yaw axis).
TEST_F(Armpc, ATiltedBaseTiltsTheArmsGravity) {
  const Vec3 q = p.armpc.rest_pose;
  const ContinuousModel m = armpc_continuous_model(p.mpc, p.armpc, standing, q, Vec3::Zero());
  Eigen::VectorXd level = state_at(q, Vec3::Zero()), tilted = level;
  const double roll = 0.001, pitch = -0.0008;  // small: the model is first order in them
  tilted[3] = roll;
  tilted[4] = pitch;
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(kSrbdInputs);
  // With no ground forces the base falls freely with the arm, so the arm's equation reads
  // M q'' + (coupling to the base's accelerations) = tau(q, g_base); the difference between the
  // tilted and the level state is the gravity torque's change alone (the base's accelerations
  // depend on the arm's joints only through it).
  const Eigen::VectorXd r_level = rates(m, level, u), r_tilted = rates(m, tilted, u);
  const Mat3 r = (Eigen::AngleAxisd(pitch, Vec3::UnitY()) * Eigen::AngleAxisd(roll, Vec3::UnitX())).toRotationMatrix();
  const Vec3 tau_change = arm_gravity_torque(p.armpc.arm, p.armpc.payload_kg, q, r.transpose() * Vec3(0, 0, -kGravity)) -
                          arm_gravity_torque(p.armpc.arm, p.armpc.payload_kg, q);
  EXPECT_GT(std::abs(tau_change[0]), 0.004);  // the yaw joint feels the roll: the payload ahead weighs sideways
  // The model's change of the arm's generalised force: its mass matrix rows times the accelerations.
  const Eigen::VectorXd dr = r_tilted - r_level;
  const Eigen::Matrix<double, 9, 1> acc = (Eigen::Matrix<double, 9, 1>() << dr.segment<3>(6), dr.segment<3>(9), dr.segment<3>(15)).finished();
  // Rebuild the 9 x 9 mass matrix's arm rows from core's point masses (as LinearMomentumAndTheArmsJointsBalance).
  const ArmMassPoints pts = arm_mass_points(p.armpc.arm, p.armpc.payload_kg, q);
  Vec3 generalized = arm_mass_matrix(p.armpc.arm, p.armpc.payload_kg, q) * Vec3(acc.segment<3>(6));
  for (std::size_t i = 0; i < kArmMassPoints; ++i) {
    const Vec3 lever = pts.position[i] - p.mpc.com_offset;
    generalized += pts.jacobian[i].transpose() * pts.mass[i] * (Vec3(acc.segment<3>(0)) + Vec3(acc.segment<3>(3)).cross(lever));
  }
  generalized += arm_rotational_inertia(p.armpc.arm, q).joint_map.transpose() * Vec3(acc.segment<3>(3));
  EXPECT_LT((generalized - tau_change).norm(), 1e-3 * tau_change.norm());
}

TEST_F(Armpc, FixedBaseArmKeepsCoresModes) {
  // With a base too heavy to move, the arm block's eigenvalues are the fixed-base arm's.
  MpcParams heavy = p.mpc;
  heavy.mass = 1e12;
  heavy.inertia = Vec3::Constant(1e12);
  const Vec3 q = p.armpc.rest_pose;
  const ContinuousModel m = armpc_continuous_model(heavy, p.armpc, standing, q, Vec3::Zero());
  const ArmLinearization lin = linearize_arm(p.armpc.arm, 2.0, p.armpc.springs, q);
  Eigen::MatrixXd arm(6, 6);
  arm << Mat3::Zero(), Mat3::Identity(), -lin.mass.inverse() * lin.stiffness, -lin.mass.inverse() * lin.damping;
  EXPECT_NEAR((m.a.block(12, 12, 6, 6) - arm).norm(), 0.0, 1e-6 * arm.norm());
}

TEST_F(Armpc, DiscretisationIsExactForHeldForces) {
  // One node against a fine Runge-Kutta integration of the continuous model, on a turned node
  // (its discretisation is the yaw-0 one turned with it).
  standing.reference.rpy.z() = 0.7;
  std::vector<SrbdStage> stages(3, standing);
  const Vec3 q = p.armpc.rest_pose + Vec3(0.05, -0.08, 0.02);
  const SrbdState x0{standing.com_linearisation, Vec3::Zero(), Vec3(0.1, 0, 0), Vec3::Zero()};
  const ArmJointState arm0{q, Vec3(0.3, 0.0, -0.2)};
  const MpcProblem prob = build_armpc_problem(p.mpc, p.armpc, x0, arm0, stages, Vec3::Zero());
  ASSERT_EQ(prob.nx(), kArmpcStates);
  const ContinuousModel m = armpc_continuous_model(p.mpc, p.armpc, standing, q, Vec3::Zero());
  Eigen::VectorXd u = Eigen::VectorXd::Constant(12, 0.0);
  for (int i = 0; i < 4; ++i) u[3 * i + 2] = 70;
  Eigen::VectorXd x = prob.x0;
  const int steps = 1000;
  const double h = p.mpc.dt / steps;
  for (int s = 0; s < steps; ++s) {
    const Eigen::VectorXd k1 = rates(m, x, u), k2 = rates(m, x + h / 2 * k1, u), k3 = rates(m, x + h / 2 * k2, u),
                          k4 = rates(m, x + h * k3, u);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const MpcStage& s0 = prob.stages[0];
  const Eigen::VectorXd predicted = s0.a * prob.x0 + s0.b * u + s0.c;
  EXPECT_NEAR((predicted - x).cwiseAbs().maxCoeff(), 0.0, 1e-10);
  // The arm's states are regularised about the rest pose; the rows see only the base.
  EXPECT_EQ(s0.x_ref.segment<3>(12), p.armpc.rest_pose);
  EXPECT_EQ(s0.q_diag.segment<3>(12), p.armpc.w_joint);
  EXPECT_EQ(s0.soft.cx.cols(), kArmpcStates);
}

TEST_F(Armpc, StructuredSolverMatchesIpoptOnAStandingProblem) {
  std::vector<SrbdStage> stages(static_cast<std::size_t>(p.mpc.horizon), standing);
  for (std::size_t k = 8; k < 12; ++k) stages[k].contact = {false, true, true, true};  // a swing on the way
  const SrbdState x0{standing.com_linearisation, Vec3(0.02, -0.01, 0), Vec3(0.05, 0.02, 0), Vec3::Zero()};
  const ArmJointState arm0{p.armpc.rest_pose + Vec3(0.1, -0.05, 0.05), Vec3(0.5, -0.3, 0.2)};
  const MpcProblem prob = build_armpc_problem(p.mpc, p.armpc, x0, arm0, stages, Vec3(10, 0, 0));
  const SolveResult s = StructuredMpcSolver().solve(prob, {});
  const SolveResult i = mpc_fixtures::tight_ipopt().solve(prob, {});
  ASSERT_EQ(s.status, SolveStatus::Ok) << s.message;
  ASSERT_EQ(i.status, SolveStatus::Ok) << i.message;
  EXPECT_TRUE(mpc_fixtures::agree(prob, s, i));
  // Without the end-effector force the plan's arm settles back toward rest (its springs and
  // dampers; the MPC moves it only through the base).
  const MpcProblem free = build_armpc_problem(p.mpc, p.armpc, x0, arm0, stages, Vec3::Zero());
  const SolveResult f = StructuredMpcSolver().solve(free, {});
  ASSERT_EQ(f.status, SolveStatus::Ok) << f.message;
  const Eigen::VectorXd& last = f.solution.x.back();
  EXPECT_LT((last.segment<3>(12) - p.armpc.rest_pose).norm(), 0.5 * (arm0.q - p.armpc.rest_pose).norm());
}

TEST(ArmpcConfig, ScenarioPayloadAndRegimeReplaceTheFilesOnes) {
  // What zimp session passes (--payload, --regime): the nominal's static weight and the ARMPC's
  // springs follow the scenario's arm, not the file's 2 kg CD.
  const ControllerParams p = load_controller_params(test::stock_config("controller_armpc.yaml"), "", "", 5.0, "ud");
  EXPECT_NEAR(p.arm_load.mass, p.armpc.arm.mass() + 5.0, 1e-12);
  EXPECT_EQ(p.armpc.payload_kg, 5.0);
  const ArmSetup setup = make_arm_setup(p.armpc.arm, 5.0, ArmRegime::UD);
  EXPECT_EQ(p.armpc.springs.damping, setup.springs.damping);
  EXPECT_EQ(p.armpc.springs.stiffness, setup.springs.stiffness);
  EXPECT_EQ(p.armpc.rest_pose, setup.q_nominal);
  // Without them, the file's.
  EXPECT_EQ(load_controller_params(test::stock_config("controller_armpc.yaml")).armpc.payload_kg, 2.0);
}

TEST(ArmpcConfig, NamesWhatIsMissingOrMisplaced) {
  const std::string stock = test::read_file(test::stock_config("controller_armpc.yaml"));
  const RobotParams robot = test::stock_robot();
  const GaitParams gait = parse_gait_config(test::read_file(test::stock_config("gait_back_diagonal_crawl_df08.yaml")), "g.yaml");
  const ArmParams arm = test::stock_arm();
  const auto message = [&](const std::string& from, const std::string& to) {
    std::string text = stock;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    try {
      parse_controller_config(text, "c.yaml", robot, gait, arm);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("model: armpc", "model: armpcc"), "c.yaml: controller.mpc.model: unknown model 'armpcc' (expected srbd or armpc)");
  EXPECT_EQ(message("model: armpc", "model: srbd"), "c.yaml: controller.armpc: only with mpc.model armpc");
  EXPECT_NE(message("regime: CD", "regime: XD").find("controller.armpc.regime"), std::string::npos);
  EXPECT_NE(message("joint_velocity:", "joint_velocty:").find("joint_velocity"), std::string::npos);
}

}  // namespace
}  // namespace zimp::controller

namespace zimp::controller {
namespace {

// The end-effector output: Y x + e0 is the end-effector's world position (the CoM, the angles
// about the node's yaw, the joints) to first order about the linearisation, exactly at it.
class ArmpcEndEffector : public ::testing::Test {
 protected:
  ControllerParams p = load_controller_params(test::stock_config("controller_armpc.yaml"));
  // The exact world end-effector: CoM, Z-Y-X angles and the arm's joints.
  Vec3 exact(const Eigen::VectorXd& x) const {
    const Mat3 r = (Eigen::AngleAxisd(x[5], Vec3::UnitZ()) * Eigen::AngleAxisd(x[4], Vec3::UnitY()) *
                    Eigen::AngleAxisd(x[3], Vec3::UnitX())).toRotationMatrix();
    const Vec3 v = arm_forward_kinematics(p.armpc.arm, x.segment<3>(12)).end_effector - p.mpc.com_offset;
    return x.segment<3>(0) + r * v;
  }
};

TEST_F(ArmpcEndEffector, TheOutputIsTheEndEffectorToFirstOrder) {
  SrbdStage st;
  st.feet = {Vec3(0.24, -0.134, 0), Vec3(0.24, 0.134, 0), Vec3(-0.24, -0.134, 0), Vec3(-0.24, 0.134, 0)};
  st.reference.position = Vec3(0.1, 0.2, 0.35);
  st.reference.rpy = Vec3(0, 0, 0.7);  // a turned node
  st.com_linearisation = st.reference.position;
  const std::vector<SrbdStage> stages(3, st);
  const SrbdState x0{st.reference.position, st.reference.rpy, Vec3::Zero(), Vec3::Zero()};
  const ArmJointState arm0{p.armpc.rest_pose, Vec3::Zero()};
  MpcProblem prob = build_armpc_problem(p.mpc, p.armpc, x0, arm0, stages, Vec3::Zero());
  const EndEffectorTarget target{Vec3(1, 2, 3), Vec3(0.1, 0, 0)};
  add_end_effector_cost(prob, p.mpc, p.armpc, arm0, stages, target);
  ASSERT_EQ(validate_problem(prob), "");
  const MpcStage& s = prob.stages[0];
  // y_ref = r - e0, so Y x - y_ref = e(x) - r: at the linearisation point exactly.
  Eigen::VectorXd x = prob.x0;
  const Vec3 r0 = target.position + p.mpc.dt * target.velocity;  // node 0's x_1 is dt ahead
  EXPECT_LT((s.y_map * x - s.y_ref - (exact(x) - r0)).norm(), 1e-12);
  // Away from it by 0.01 in every angle and joint and 0.05 m: the error is second order.
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(kArmpcStates);
  dx.segment<3>(0) = Vec3(0.05, -0.03, 0.02);
  dx.segment<3>(3) = Vec3(0.01, -0.01, 0.01);
  dx.segment<3>(12) = Vec3(0.01, 0.01, -0.01);
  x += dx;
  EXPECT_LT((s.y_map * x - s.y_ref - (exact(x) - r0)).norm(), 5e-4);
  // The target moves on along the horizon, and the base's weights are the end-effector task's.
  EXPECT_LT((prob.stages[2].y_ref - s.y_ref - 2 * p.mpc.dt * target.velocity).norm(), 1e-12);
  EXPECT_EQ(Vec3(s.q_diag.segment<3>(3)), p.armpc.ee_w_base_rpy);
  EXPECT_EQ(Vec3(s.y_weight), p.armpc.w_ee);
}

}  // namespace
}  // namespace zimp::controller
