#include <gtest/gtest.h>

#include <random>

#include "test_configs.hpp"
#include "zimp/core/leg_kinematics.hpp"

namespace zimp {
namespace {

TEST(LegKinematics, StandingPoseFootBelowThighJoint) {
  const RobotParams robot = test::stock_robot();
  const Vec3 q = robot.standing_joints;  // (0, 0.9, -1.8): thigh and calf symmetric about vertical
  const double depth = 2 * 0.25 * std::cos(0.9);
  EXPECT_TRUE(leg_foot_position(robot, Leg::FR, q).isApprox(Vec3(0.2399, -0.051 - 0.083, -depth), 1e-12));
  EXPECT_TRUE(leg_foot_position(robot, Leg::RL, q).isApprox(Vec3(-0.2399, 0.051 + 0.083, -depth), 1e-12));
}

TEST(LegKinematics, HipAbductionRotatesAboutX) {
  const RobotParams robot = test::stock_robot();
  // Straight leg pointing down, hip rolled by 90 deg: the foot swings to +y (left) for any leg.
  const Vec3 p = leg_foot_position(robot, Leg::FL, Vec3(M_PI / 2, 0, 0));
  EXPECT_TRUE(p.isApprox(Vec3(0.2399, 0.051 + 0.5, 0.083), 1e-12));
}

TEST(LegKinematics, JacobianMatchesFiniteDifferences) {
  const RobotParams robot = test::stock_robot();
  const Vec3 q(0.2, 0.7, -1.5);
  for (Leg leg : {Leg::FR, Leg::FL, Leg::RR, Leg::RL}) {
    const Mat3 j = leg_foot_jacobian(robot, leg, q);
    for (int i = 0; i < 3; ++i) {
      Vec3 dq = Vec3::Zero();
      dq[i] = 1e-6;
      const Vec3 fd = (leg_foot_position(robot, leg, q + dq) - leg_foot_position(robot, leg, q - dq)) / 2e-6;
      EXPECT_TRUE(fd.isApprox(j.col(i), 1e-7)) << "leg " << static_cast<int>(leg) << " joint " << i;
    }
  }
}

TEST(LegKinematics, InverseKinematicsRoundTrips) {
  const RobotParams robot = test::stock_robot();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> hip(-0.6, 0.6), thigh(0.2, 1.6), calf(-2.6, -0.8);
  for (int n = 0; n < 200; ++n) {
    const Vec3 q(hip(rng), thigh(rng), calf(rng));
    const Leg leg = static_cast<Leg>(n % 4);
    const auto solved = leg_inverse_kinematics(robot, leg, leg_foot_position(robot, leg, q));
    ASSERT_TRUE(solved.has_value());
    EXPECT_TRUE(solved->isApprox(q, 1e-9)) << solved->transpose() << " vs " << q.transpose();
  }
}

TEST(LegKinematics, UnreachableFootIsRefused) {
  const RobotParams robot = test::stock_robot();
  EXPECT_FALSE(leg_inverse_kinematics(robot, Leg::FR, Vec3(0.24, -0.13, -0.8)).has_value());
}

TEST(LegKinematics, StanceTorqueIsMinusJacobianTransposeForce) {
  const RobotParams robot = test::stock_robot();
  const Vec3 q = robot.standing_joints;
  // Standing, foot straight below the thigh joint: a 60 N vertical ground force loads only the
  // knee: tau_calf = -(d foot_z / d q_calf) * 60 = -(l2 sin(q2+q3)) * 60.
  const Vec3 tau = leg_stance_torque(robot, Leg::FR, q, Vec3(0, 0, 60));
  EXPECT_NEAR(tau[1], 0.0, 1e-12);
  EXPECT_NEAR(tau[2], -0.25 * std::sin(0.9 - 1.8) * 60.0, 1e-12);
  EXPECT_NEAR(tau[0], -(-0.083) * 60.0, 1e-12);  // lateral lever of the thigh offset
}

}  // namespace
}  // namespace zimp
