#include <gtest/gtest.h>

#include "test_configs.hpp"
#include "zimp/core/arm_model.hpp"
#include "zimp/core/leg_kinematics.hpp"
#include "zimp/core/whole_body.hpp"

namespace zimp {
namespace {

LegJoints standing(const RobotParams& r) {
  LegJoints q;
  for (int i = 0; i < 4; ++i) q.segment<3>(3 * i) = r.standing_joints;
  return q;
}

TEST(WholeBody, MirroringRules) {
  const RobotParams r = test::stock_robot();
  EXPECT_DOUBLE_EQ(mirrored_leg_link(r, Leg::FL, LegLink::Hip).com.y(), -r.hip.com.y());
  EXPECT_DOUBLE_EQ(mirrored_leg_link(r, Leg::RR, LegLink::Hip).com.x(), -r.hip.com.x());
  EXPECT_DOUBLE_EQ(mirrored_leg_link(r, Leg::RR, LegLink::Thigh).com.x(), r.thigh.com.x());
  EXPECT_DOUBLE_EQ(mirrored_leg_link(r, Leg::RL, LegLink::Calf).com.y(), -r.calf.com.y());
}

TEST(WholeBody, CalfFrameEndsAtTheFoot) {
  const RobotParams r = test::stock_robot();
  const Vec3 q(0.3, 0.8, -1.6);
  for (int i = 0; i < 4; ++i) {
    const Leg leg = static_cast<Leg>(i);
    const Frame calf = leg_link_frame(r, leg, LegLink::Calf, q);
    EXPECT_TRUE((calf.origin + calf.rotation * Vec3(0, 0, -r.calf_length)).isApprox(leg_foot_position(r, leg, q), 1e-12));
  }
}

TEST(WholeBody, FeetInWorldFollowTheBasePose) {
  const RobotParams r = test::stock_robot();
  const BasePose base{Vec3(1.0, 2.0, 0.35), Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()))};
  const auto feet = feet_in_world(r, base, standing(r));
  // Yawed 90 deg: the FR foot (base x 0.2399, y -0.134) lands at world (1 + 0.134, 2 + 0.2399).
  EXPECT_TRUE(feet[0].isApprox(Vec3(1.0 + 0.134, 2.0 + 0.2399, 0.35 - 0.5 * std::cos(0.9)), 1e-9));
}

// With the rod arm, whose links' CoMs are their midpoints (an independent check of arm_link_com).
TEST(WholeBody, ComIsTheMassWeightedMeanOfTheParts) {
  const RobotParams r = test::stock_robot();
  const ArmParams a = test::rod_arm();
  const BasePose base{Vec3(0, 0, 0.35), Quat::Identity()};
  const LegJoints q = standing(r);
  const MassPoint robot = robot_com(r, base, q);
  EXPECT_NEAR(robot.mass, r.total_mass(), 1e-12);
  // Left-right symmetric legs: the robot's lateral CoM is the trunk's offset scaled by its share.
  EXPECT_NEAR(robot.com.y(), r.trunk.com.y() * r.trunk.mass / r.total_mass(), 1e-12);
  EXPECT_LT(robot.com.z(), 0.35);  // the legs hang below the trunk

  const Vec3 q_arm = *arm_nominal_configuration(a);
  const MassPoint all = whole_body_com(r, a, 2.5, base, q, q_arm);
  EXPECT_NEAR(all.mass, r.total_mass() + 1.5 + 2.5, 1e-12);
  const Vec3 ee = base.position + arm_forward_kinematics(a, q_arm).end_effector;
  const ArmPose p = arm_forward_kinematics(a, q_arm);
  const Vec3 rods = base.position + 0.5 * (a.mount + p.link1_rotation * Vec3(0.15, 0, 0)) + 0.5 * (p.elbow + p.link2_rotation * Vec3(0.15, 0, 0));
  EXPECT_TRUE(all.com.isApprox((robot.com * robot.mass + rods * 1.5 + ee * 2.5) / all.mass, 1e-12));
}

TEST(WholeBody, RollPitchYaw) {
  const Quat q = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(-0.1, Vec3::UnitY())) *
                 Quat(Eigen::AngleAxisd(0.05, Vec3::UnitX()));
  EXPECT_TRUE(roll_pitch_yaw(q).isApprox(Vec3(0.05, -0.1, 0.3), 1e-12));
}

// The leg's gravity torque is minus the gradient of its links' potential energy (central
// differences), on every leg, tilted gravity included; it vanishes without gravity.
TEST(WholeBody, LegGravityTorqueIsMinusTheGradientOfThePotential) {
  const RobotParams r = test::stock_robot();
  const Vec3 gravity = Eigen::AngleAxisd(0.2, Vec3(1, 2, 0).normalized()) * Vec3(0, 0, -kGravity);
  const auto potential = [&](Leg leg, const Vec3& q) {
    double v = 0.0;
    for (LegLink l : {LegLink::Hip, LegLink::Thigh, LegLink::Calf}) {
      const Frame f = leg_link_frame(r, leg, l, q);
      const RigidLink link = mirrored_leg_link(r, leg, l);
      v -= link.mass * gravity.dot(f.origin + f.rotation * link.com);
    }
    return v;
  };
  const Vec3 q(0.2, 0.9, -1.7);
  constexpr double h = 1e-6;
  for (int i = 0; i < 4; ++i) {
    const Leg leg = static_cast<Leg>(i);
    const Vec3 tau = leg_gravity_torque(r, leg, q, gravity);
    for (int j = 0; j < 3; ++j) {
      const Vec3 dq = h * Vec3::Unit(j);
      EXPECT_NEAR(tau[j], -(potential(leg, q + dq) - potential(leg, q - dq)) / (2 * h), 1e-7) << i << " " << j;
    }
  }
  EXPECT_EQ(leg_gravity_torque(r, Leg::FR, q, Vec3::Zero()), Vec3::Zero());
  // Upright, the thigh and calf joints carry the leg's weight.
  EXPECT_GT(std::abs(leg_gravity_torque(r, Leg::FR, q, Vec3(0, 0, -kGravity))[1]), 0.1);
}

// The mass matrix's kinetic energy is the links' own, from their frames moved along qd (central
// differences of the CoMs and rotations), plus the rotors' reflected inertia.
TEST(WholeBody, LegMassMatrixGivesTheLinksKineticEnergy) {
  const RobotParams r = test::stock_robot();
  const Vec3 q(0.2, 0.9, -1.7);
  constexpr double h = 1e-6;
  // Every entry of M: the unit rates give its diagonal, their pairwise sums the rest.
  for (const Vec3& qd : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 0), Vec3(0, 1, 1), Vec3(1, 0, 1), Vec3(1.3, -2.1, 3.4)})
  for (int i = 0; i < 4; ++i) {
    const Leg leg = static_cast<Leg>(i);
    double energy = 0.5 * qd.dot(r.armature.cwiseProduct(qd));
    for (LegLink l : {LegLink::Hip, LegLink::Thigh, LegLink::Calf}) {
      const RigidLink link = mirrored_leg_link(r, leg, l);
      const Frame a = leg_link_frame(r, leg, l, q - h * qd), b = leg_link_frame(r, leg, l, q + h * qd), f = leg_link_frame(r, leg, l, q);
      const Vec3 v = ((b.origin + b.rotation * link.com) - (a.origin + a.rotation * link.com)) / (2 * h);
      const Mat3 w = (b.rotation - a.rotation) / (2 * h) * f.rotation.transpose();  // skew(omega)
      const Vec3 omega(w(2, 1), w(0, 2), w(1, 0));
      energy += 0.5 * link.mass * v.squaredNorm() + 0.5 * omega.dot(f.rotation * link.inertia.asDiagonal() * f.rotation.transpose() * omega);
    }
    const Mat3 m = leg_mass_matrix(r, leg, q);
    EXPECT_NEAR(0.5 * qd.dot(m * qd), energy, 1e-8 * energy) << i << " " << qd.transpose();
    EXPECT_GT(m.ldlt().vectorD().minCoeff(), 0.0) << i;
  }
}

// leg_inertial_torque is Lagrange's equation of the kinetic energy: d/dt (M qd) - 1/2 qd' dM/dq qd
// along q(t) = q + qd t + qdd t^2 / 2, each derivative by its own central difference.
TEST(WholeBody, LegInertialTorqueIsLagrangesEquation) {
  const RobotParams r = test::stock_robot();
  const Vec3 q(-0.1, 0.7, -1.4), qd(0.8, 2.5, -3.0), qdd(4.0, -12.0, 20.0);
  constexpr double h = 1e-5;
  for (int i = 0; i < 4; ++i) {
    const Leg leg = static_cast<Leg>(i);
    const auto momentum = [&](double t) { return Vec3(leg_mass_matrix(r, leg, q + qd * t + 0.5 * qdd * t * t) * (qd + qdd * t)); };
    const Vec3 dmomentum = (momentum(h) - momentum(-h)) / (2 * h);
    Vec3 expected = dmomentum;
    for (int j = 0; j < 3; ++j) {
      const Vec3 dq = h * Vec3::Unit(j);
      const double up = qd.dot(leg_mass_matrix(r, leg, q + dq) * qd), down = qd.dot(leg_mass_matrix(r, leg, q - dq) * qd);
      expected[j] -= 0.25 * (up - down) / h;
    }
    const Vec3 tau = leg_inertial_torque(r, leg, q, qd, qdd);
    EXPECT_LT((tau - expected).cwiseAbs().maxCoeff(), 1e-6 * expected.cwiseAbs().maxCoeff()) << i << ": " << tau.transpose() << " vs " << expected.transpose();
  }
  // At rest it is M qdd alone, and nothing without an acceleration.
  EXPECT_LT((leg_inertial_torque(r, Leg::FL, q, Vec3::Zero(), qdd) - leg_mass_matrix(r, Leg::FL, q) * qdd).norm(), 1e-12);
  EXPECT_EQ(leg_inertial_torque(r, Leg::FL, q, Vec3::Zero(), Vec3::Zero()), Vec3::Zero());
}

}  // namespace
}  // namespace zimp
