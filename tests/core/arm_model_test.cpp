#include <gtest/gtest.h>

#include <random>

#include "test_configs.hpp"
#include "zimp/core/arm_model.hpp"

namespace zimp {
namespace {

// The arm's geometry with no spring sets: mount (0.25, 0, 0.06), links 0.3 m, rods 0.75 kg.
ArmParams bare_arm() {
  ArmParams a;
  a.mount = Vec3(0.25, 0.0, 0.06);
  a.link_radius = 0.015;
  set_rod_links(a, 0.30, 0.30, 0.75, 0.75);
  a.nominal_ee = Vec3(0.70, 0.0, 0.0);
  a.joint_lower = Vec3(-1.5, -2.0, -0.2);
  a.joint_upper = Vec3(1.5, 1.0, 2.8);
  return a;
}

TEST(ArmModel, ForwardKinematicsAtHandPoses) {
  const ArmParams a = bare_arm();
  EXPECT_TRUE(arm_forward_kinematics(a, Vec3(0, 0, 0)).end_effector.isApprox(a.mount + Vec3(0.6, 0, 0), 1e-12));
  EXPECT_TRUE(arm_forward_kinematics(a, Vec3(M_PI / 2, 0, 0)).end_effector.isApprox(a.mount + Vec3(0, 0.6, 0), 1e-12));
  // Positive pitch turns the link down.
  EXPECT_TRUE(arm_forward_kinematics(a, Vec3(0, M_PI / 2, 0)).end_effector.isApprox(a.mount + Vec3(0, 0, -0.6), 1e-12));
  const ArmPose bent = arm_forward_kinematics(a, Vec3(0, -M_PI / 2, M_PI / 2));  // up, then forward
  EXPECT_TRUE(bent.elbow.isApprox(a.mount + Vec3(0, 0, 0.3), 1e-12));
  EXPECT_TRUE(bent.end_effector.isApprox(a.mount + Vec3(0.3, 0, 0.3), 1e-12));
}

TEST(ArmModel, JacobianMatchesFiniteDifferences) {
  const ArmParams a = bare_arm();
  const Vec3 q(0.3, -0.6, 1.2);
  const Mat3 j = arm_ee_jacobian(a, q);
  for (int i = 0; i < 3; ++i) {
    Vec3 dq = Vec3::Zero();
    dq[i] = 1e-6;
    const Vec3 fd = (arm_forward_kinematics(a, q + dq).end_effector - arm_forward_kinematics(a, q - dq).end_effector) / 2e-6;
    EXPECT_TRUE(fd.isApprox(j.col(i), 1e-7)) << i;
  }
}

TEST(ArmModel, InverseKinematicsIsElbowUpAndRoundTrips) {
  const ArmParams a = bare_arm();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> yaw(-1.0, 1.0), pitch(-1.2, 0.3), elbow(0.3, 2.5);
  for (int n = 0; n < 200; ++n) {
    const Vec3 q(yaw(rng), pitch(rng), elbow(rng));
    const auto solved = arm_inverse_kinematics(a, arm_forward_kinematics(a, q).end_effector);
    ASSERT_TRUE(solved.has_value());
    EXPECT_TRUE(solved->isApprox(q, 1e-9));
  }
  EXPECT_FALSE(arm_inverse_kinematics(a, a.mount + Vec3(0.7, 0, 0)).has_value());
}

TEST(ArmModel, SpringDamperLaw) {
  ArmJointSprings s{Vec3(5, 15, 5), Vec3(2.7, 2.7, 2.7), Vec3(0.1, -0.2, 0.3)};
  const Vec3 tau = arm_spring_damper_torque(s, Vec3(0.2, -0.2, 0.0), Vec3(1.0, 0.0, -2.0));
  EXPECT_TRUE(tau.isApprox(Vec3(-5 * 0.1 - 2.7, 0.0, -5 * (-0.3) + 2.7 * 2.0), 1e-12));
}

TEST(ArmModel, MassMatrixHandCaseAtFullStretch) {
  const ArmParams a = bare_arm();
  const double payload = 2.5, m = 0.75, l = 0.3, r = a.link_radius;
  const Mat3 mm = arm_mass_matrix(a, payload, Vec3::Zero());
  // Elbow joint: rod 2 about its end (m l^2/3 + m r^2/4) plus the payload at l.
  EXPECT_NEAR(mm(2, 2), m * l * l / 3 + m * r * r / 4 + payload * l * l, 1e-12);
  // Shoulder pitch: rod 1 about its end, rod 2 (centre at 1.5 l) and the payload at 2 l.
  const double rod = m * (3 * r * r + l * l) / 12;
  EXPECT_NEAR(mm(1, 1), (rod + m * l * l / 4) + (rod + m * 2.25 * l * l) + payload * 4 * l * l, 1e-12);
  EXPECT_NEAR(mm(0, 2), 0.0, 1e-12);  // yaw and pitch decouple in a horizontal stretch
  EXPECT_TRUE(mm.isApprox(mm.transpose(), 1e-14));
}

TEST(ArmModel, GravityTorqueIsMinusPotentialGradient) {
  const ArmParams a = bare_arm();
  const double payload = 2.0;
  auto potential = [&](const Vec3& q) {
    const ArmPose p = arm_forward_kinematics(a, q);
    const Vec3 c1 = a.mount + p.link1_rotation * Vec3(0.15, 0, 0);
    const Vec3 c2 = p.elbow + p.link2_rotation * Vec3(0.15, 0, 0);
    return kGravity * (0.75 * c1.z() + 0.75 * c2.z() + payload * p.end_effector.z());
  };
  const Vec3 q(0.4, -0.5, 1.3);
  const Vec3 tau = arm_gravity_torque(a, payload, q);
  for (int i = 0; i < 3; ++i) {
    Vec3 dq = Vec3::Zero();
    dq[i] = 1e-6;
    EXPECT_NEAR(tau[i], -(potential(q + dq) - potential(q - dq)) / 2e-6, 1e-6);
  }
}

TEST(ArmModel, RestPositionsMakeNominalTheEquilibrium) {
  const ArmParams a = test::rod_arm();
  const auto q = arm_nominal_configuration(a);
  ASSERT_TRUE(q.has_value());
  EXPECT_TRUE(arm_forward_kinematics(a, *q).end_effector.isApprox(a.nominal_ee, 1e-12));
  const Vec3 k(5, 15, 5);
  ArmJointSprings s{k, Vec3::Zero(), arm_rest_for_equilibrium(a, 2.5, k, *q)};
  const Vec3 net = arm_spring_damper_torque(s, *q, Vec3::Zero()) + arm_gravity_torque(a, 2.5, *q);
  EXPECT_LT(net.norm(), 1e-12);
}

// The momentum observer's velocity term is the kinetic energy's gradient at fixed joint rates,
// dT/dq_i with T = 0.5 dq' M(q) dq (what the Lagrangian's dL/dq adds to dp/dt).
TEST(ArmModel, MomentumVelocityTermIsTheKineticEnergyGradient) {
  const ArmParams a = test::rod_arm();
  const Vec3 q(0.3, -0.4, 1.1), dq(0.8, -1.3, 2.0);
  const auto kinetic = [&](const Vec3& at) { return 0.5 * dq.dot(arm_mass_matrix(a, 2.0, at) * dq); };
  const Vec3 term = arm_momentum_velocity_term(a, 2.0, q, dq);
  for (int i = 0; i < 3; ++i) {
    Vec3 h = Vec3::Zero();
    h[i] = 1e-5;
    EXPECT_NEAR(term[i], (kinetic(q + h) - kinetic(q - h)) / 2e-5, 1e-6) << "joint " << i;
  }
  EXPECT_EQ(arm_momentum_velocity_term(a, 2.0, q, Vec3::Zero()), Vec3::Zero());
}

// Gravity in any direction: the stock field gives the stock torque, and the torque is linear in it.
TEST(ArmModel, GravityTorqueInAnyField) {
  const ArmParams a = test::rod_arm();
  const Vec3 q(0.2, -0.5, 0.9);
  EXPECT_EQ(arm_gravity_torque(a, 2.0, q, Vec3(0, 0, -kGravity)), arm_gravity_torque(a, 2.0, q));
  const Vec3 g1(1.0, -2.0, -9.0), g2(-0.5, 0.3, 0.7);
  const Vec3 sum = arm_gravity_torque(a, 2.0, q, g1) + arm_gravity_torque(a, 2.0, q, g2);
  EXPECT_LT((arm_gravity_torque(a, 2.0, q, g1 + g2) - sum).norm(), 1e-12);
}

}  // namespace
}  // namespace zimp

namespace zimp {
namespace {

// The lab's arm (datasets/configs/arm.yaml): its zero pose is the released model's, the
// inverse kinematics finds it and round-trips elsewhere, and gravity is the potential's gradient
// with every link's mass where the file puts it.
TEST(LabArm, ZeroPoseIsTheReleasedModelsAndTheInverseKinematicsRoundTrips) {
  const ArmParams a = test::stock_arm();
  const ArmPose zero = arm_forward_kinematics(a, Vec3::Zero());
  EXPECT_LT((zero.pitch_joint - Vec3(0.3448, 0, 0.164)).norm(), 1e-12);
  EXPECT_LT((zero.elbow - Vec3(0.5165, 0, 0.3485)).norm(), 1e-12);
  EXPECT_LT((zero.end_effector - Vec3(0.5565, 0, 0.1085)).norm(), 1e-12);
  EXPECT_LT((zero.payload - Vec3(0.5565, 0, 0.0985)).norm(), 1e-12);
  const auto nominal = arm_nominal_configuration(a);
  ASSERT_TRUE(nominal);
  EXPECT_LT(nominal->norm(), 1e-9);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> yaw(-1.2, 1.2), pitch(-0.4, 1.0), elbow(-1.5, 0.3);
  for (int k = 0; k < 50; ++k) {
    const Vec3 q(yaw(rng), pitch(rng), elbow(rng));
    const auto back = arm_inverse_kinematics(a, arm_forward_kinematics(a, q).end_effector);
    ASSERT_TRUE(back) << q.transpose();
    EXPECT_LT((*back - q).norm(), 1e-9) << q.transpose();
  }
}

// The links' rotational inertia as a turning base feels it (what the ARMPC's mass matrix and the
// identification add; ArmOnAMovingBase checks it against MuJoCo): every link turns with the yaw
// joint about the base's z, so the map's yaw column is the total's z column, and the links'
// rotational share of the mass matrix's yaw entry is z' total z.
TEST(LabArm, RotationalInertiaIsTheMassMatrixsRotationalShare) {
  const ArmParams a = test::stock_arm();
  const double payload = 2.0;
  for (const Vec3& q : {Vec3(0.3, 0.2, -0.4), Vec3(-0.8, 0.6, 0.1), Vec3(0.0, 0.0, 0.0)}) {
    const ArmRotationalInertia r = arm_rotational_inertia(a, q);
    EXPECT_LT((r.joint_map.col(0) - r.total.col(2)).norm(), 1e-15) << q.transpose();
    double point_share = 0.0;
    for (const ArmPoint& p : arm_points(a, payload, q)) point_share += p.mass * p.jacobian.col(0).squaredNorm();
    EXPECT_NEAR(arm_mass_matrix(a, payload, q)(0, 0) - point_share, r.total(2, 2), 1e-12) << q.transpose();
    EXPECT_GT(r.total(2, 2), 1e-3);  // the lab's three links: some 1e-3 kg m^2 each about the vertical
    EXPECT_LT((r.total - r.total.transpose()).norm(), 1e-15);
  }
}

TEST(LabArm, GravityTorqueIsMinusThePotentialsGradient) {
  const ArmParams a = test::stock_arm();
  const double payload = 2.0;
  const auto potential = [&](const Vec3& q) {
    const ArmPose p = arm_forward_kinematics(a, q);
    return kGravity * (a.link0.mass * arm_link_com(a, p, 0).z() + a.link1.mass * arm_link_com(a, p, 1).z() +
                       a.link2.mass * arm_link_com(a, p, 2).z() + payload * p.payload.z());
  };
  const Vec3 q(0.3, 0.2, -0.4);
  const Vec3 tau = arm_gravity_torque(a, payload, q);
  for (int i = 0; i < 3; ++i) {
    Vec3 dq = Vec3::Zero();
    dq[i] = 1e-6;
    EXPECT_NEAR(tau[i], -(potential(q + dq) - potential(q - dq)) / 2e-6, 1e-6) << "joint " << i;
  }
  // Link 0 turns about the vertical yaw axis only: it adds mass, no gravity torque.
  EXPECT_NEAR(a.mass(), 0.554 + 0.554 + 0.2, 1e-12);
}

}  // namespace
}  // namespace zimp
