// The nominal MPC's fixed arm wrench: the arm and payload's weight at their static pose (the
// arm config's nominal_ee), whatever the arm does and whatever the plant knows.
#include <gtest/gtest.h>

#include "../core/test_configs.hpp"
#include "controller_fixtures.hpp"
#include "zimp/channels.hpp"
#include "zimp/controller/walk_control.hpp"
#include "zimp/core/arm_model.hpp"

namespace zimp::controller {
namespace {

TEST(StaticArm, LoadIsTheRodsAndThePayloadAtTheNominalPose) {
  const ArmParams arm = test::rod_arm();
  const StaticArmLoad load = static_arm_load(arm, 2.0);
  EXPECT_NEAR(load.mass, 0.75 + 0.75 + 2.0, 1e-12);
  // By hand: each rod's mass at its middle, the payload at the end-effector.
  const ArmPose pose = arm_forward_kinematics(arm, *arm_nominal_configuration(arm));
  EXPECT_NEAR((pose.end_effector - arm.nominal_ee).norm(), 0.0, 1e-9);
  const Vec3 by_hand = (0.75 * 0.5 * (arm.mount + pose.elbow) + 0.75 * 0.5 * (pose.elbow + pose.end_effector) +
                        2.0 * pose.end_effector) /
                       3.5;
  EXPECT_NEAR((load.com - by_hand).norm(), 0.0, 1e-12);
  // The rod arm carries the load ahead of the trunk, near the base's height.
  EXPECT_GT(load.com.x(), arm.mount.x());
  EXPECT_LT(load.com.x(), arm.nominal_ee.x());
  // Without a payload only the rods.
  EXPECT_NEAR(static_arm_load(arm, 0.0).mass, 1.5, 1e-12);
}

TEST(StaticArm, OutOfReachNominalPoseIsAConfigError) {
  ArmParams arm = test::stock_arm();
  arm.nominal_ee = Vec3(2.0, 0, 0);
  EXPECT_THROW(static_arm_load(arm, 2.0), std::invalid_argument);
}

class StaticArmWrench : public ::testing::Test {
 protected:
  ControllerParams p = test::stock_controller();
  BodyState body;
  void SetUp() override {
    body.position = Vec3(1.0, -0.5, 0.36);
    body.rotation = Mat3::Identity();
  }
};

TEST_F(StaticArmWrench, IsTheWeightAtTheStaticPoseAboutTheCom) {
  ASSERT_EQ(p.wrench_source, WrenchSource::StaticArm);
  const double weight = p.arm_load.mass * kGravity;
  const Disturbance d = static_arm_wrench(p, body);
  EXPECT_NEAR((d.force - Vec3(0, 0, -weight)).norm(), 0.0, 1e-12);
  // Level base: the weight ahead of the CoM pitches the nose down (+y torque), its lateral
  // offset rolls, nothing about z.
  const Vec3 arm = p.arm_load.com - p.mpc.com_offset;
  EXPECT_NEAR(d.torque.y(), arm.x() * weight, 1e-9);
  EXPECT_NEAR(d.torque.x(), -arm.y() * weight, 1e-9);
  EXPECT_NEAR(d.torque.z(), 0.0, 1e-12);
  EXPECT_GT(d.torque.y(), 5.0);  // the arm and 2 kg some 0.2 m ahead
}

TEST_F(StaticArmWrench, TurnsWithTheBaseAndKeepsGravityVertical) {
  const Disturbance level = static_arm_wrench(p, body);
  body.rotation = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();  // yawed a quarter turn
  const Disturbance yawed = static_arm_wrench(p, body);
  EXPECT_NEAR((yawed.force - level.force).norm(), 0.0, 1e-12);
  EXPECT_NEAR(yawed.torque.x(), -level.torque.y(), 1e-9);  // the arm now points along world y
  EXPECT_NEAR(yawed.torque.y(), level.torque.x(), 1e-9);
}

TEST_F(StaticArmWrench, IgnoresTheArmsMotionAndNamesNoInput) {
  // The arm swung far from its nominal pose: the nominal MPC still sees the static weight.
  arm_state_t swung{};
  swung.q[0] = 0.8;
  swung.q[1] = -0.5;
  swung.dq[2] = 3.0;
  wrench_t w{};
  w.force[0] = 30.0;  // an observer's estimate: not used by the static_arm source
  const WalkInputs in{&swung, &w, std::nullopt, std::nullopt};
  input_ref_t used;
  const Disturbance d = disturbance_from(p, body, in, used);
  const Disturbance fixed = static_arm_wrench(p, body);
  EXPECT_EQ(d.force, fixed.force);
  EXPECT_EQ(d.torque, fixed.torque);
  EXPECT_TRUE(used.channel.empty());
}

TEST_F(StaticArmWrench, ObserverAddsTheEndEffectorWrenchOnTop) {
  p.wrench_source = WrenchSource::Observer;
  wrench_t w{};
  w.seq = 9;
  w.force[0] = 30.0;
  w.point[0] = 1.6;
  w.point[1] = -0.5;
  w.point[2] = 0.46;  // 0.1 m above the base origin
  const WalkInputs in{nullptr, &w, std::nullopt, std::nullopt};
  input_ref_t used;
  const Disturbance d = disturbance_from(p, body, in, used);
  const Disturbance fixed = static_arm_wrench(p, body);
  EXPECT_NEAR((d.force - fixed.force - Vec3(30, 0, 0)).norm(), 0.0, 1e-12);
  const Vec3 r = Vec3(1.6, -0.5, 0.46) - (body.position + p.mpc.com_offset);
  EXPECT_NEAR((d.torque - fixed.torque - r.cross(Vec3(30, 0, 0))).norm(), 0.0, 1e-9);
  EXPECT_EQ(used.channel, channel::kWrench);
  EXPECT_EQ(used.seq, 9);
}

TEST_F(StaticArmWrench, NoneIsZero) {
  p.wrench_source = WrenchSource::None;
  const Disturbance d = static_arm_wrench(p, body);
  EXPECT_EQ(d.force, Vec3::Zero());
  EXPECT_EQ(d.torque, Vec3::Zero());
}

}  // namespace
}  // namespace zimp::controller
