// Hand-computed ZMP cases (reference/aliengo.md sign convention: f_ext acts on the system).
#include <gtest/gtest.h>

#include "zimp/core/zmp.hpp"

namespace zimp {
namespace {

constexpr double kTol = 1e-12;

ZmpInput still(double m, Vec3 com) { return {m, com, Vec3::Zero(), {}}; }

TEST(Zmp, StaticIsCoMProjection) {
  const Vec2 z = zmp_planar(still(24.0, Vec3(0.1, -0.05, 0.35)));
  EXPECT_NEAR(z.x(), 0.1, kTol);
  EXPECT_NEAR(z.y(), -0.05, kTol);
}

TEST(Zmp, ForwardAccelerationMovesZmpBack) {
  ZmpInput in = still(20.0, Vec3(0.1, 0.0, 0.4));
  in.com_acc = Vec3(1.0, -0.5, 0.0);
  const Vec2 z = zmp_planar(in);
  EXPECT_NEAR(z.x(), 0.1 - 0.4 * 1.0 / 9.81, kTol);
  EXPECT_NEAR(z.y(), 0.0 + 0.4 * 0.5 / 9.81, kTol);
}

TEST(Zmp, VerticalAccelerationScalesTheLever) {
  ZmpInput in = still(20.0, Vec3(0.0, 0.0, 0.4));
  in.com_acc = Vec3(1.0, 0.0, 2.0);
  EXPECT_NEAR(zmp_planar(in).x(), -0.4 * 1.0 / (9.81 + 2.0), kTol);
}

TEST(Zmp, HorizontalPushAtHeightMovesZmpWithThePush) {
  ZmpInput in = still(20.0, Vec3(0.1, 0.0, 0.4));
  in.external = {Vec3(10.0, 0.0, 0.0), Vec3(0.3, 0.0, 0.5)};
  // x = (m g x + z_e f_x) / (m g)
  EXPECT_NEAR(zmp_planar(in).x(), (20.0 * 9.81 * 0.1 + 0.5 * 10.0) / (20.0 * 9.81), kTol);
}

TEST(Zmp, DownwardLoadAheadPullsZmpForward) {
  ZmpInput in = still(20.0, Vec3(0.0, 0.0, 0.4));
  in.external = {Vec3(0.0, 0.0, -24.525), Vec3(0.6, 0.1, 0.35)};  // a 2.5 kg load's weight
  const double den = 20.0 * 9.81 + 24.525;
  EXPECT_NEAR(zmp_planar(in).x(), 0.6 * 24.525 / den, kTol);
  EXPECT_NEAR(zmp_planar(in).y(), 0.1 * 24.525 / den, kTol);
}

TEST(Zmp, RaisedGroundUsesHeightAboveGround) {
  ZmpInput in = still(20.0, Vec3(0.0, 0.0, 0.9));
  in.com_acc = Vec3(1.0, 0.0, 0.0);
  EXPECT_NEAR(zmp_planar(in, 0.5).x(), -0.4 / 9.81, kTol);
}

TEST(Zmp, GeneralFormOnFlatGroundEqualsPlanar) {
  ZmpInput in{23.0, Vec3(0.05, 0.02, 0.38), Vec3(0.3, -0.2, 0.5), {Vec3(5.0, -3.0, -10.0), Vec3(0.7, 0.0, 0.33)}};
  const Vec2 planar = zmp_planar(in);
  const Vec3 general = zmp_general(in, Vec3::Zero(), Vec3::UnitZ());
  EXPECT_NEAR(general.x(), planar.x(), kTol);
  EXPECT_NEAR(general.y(), planar.y(), kTol);
  EXPECT_NEAR(general.z(), 0.0, kTol);
}

TEST(Zmp, GeneralFormOnInclinedPlaneBalancesMoments) {
  ZmpInput in{20.0, Vec3(0.1, 0.0, 0.5), Vec3(0.5, 0.2, 0.0), {Vec3(8.0, 0.0, 0.0), Vec3(0.4, 0.0, 0.6)}};
  const Vec3 n = Vec3(0.2, 0.0, 1.0).normalized();
  const Vec3 o(0.0, 0.0, 0.05);
  const Vec3 p = zmp_general(in, o, n);
  EXPECT_NEAR(n.dot(p - o), 0.0, kTol);  // on the plane
  // The moment of gravity, inertia and f_ext about p has no component along the plane.
  const Vec3 gi = in.mass * (Vec3(0, 0, -kGravity) - in.com_acc);
  const Vec3 moment = (in.com - p).cross(gi) + (in.external.point - p).cross(in.external.force);
  EXPECT_NEAR((moment - n * n.dot(moment)).norm(), 0.0, 1e-10);
}

TEST(Zmp, PassiveInterfaceFormEqualsPlanarWithSpringForce) {
  // The robot alone (m_r) with the load's weight and the spring-damper force acting on it at
  // the end-effector: eq. 13 must agree with the planar form.
  PassiveInterfaceState s{24.0, 0.02, 0.36, 0.4, 2.5, 0.71, 0.70, 0.35, 0.2, 300.0, 12.0};
  const double spring = s.stiffness * (s.load_position - s.load_rest_position) + s.damping * s.load_velocity;
  ZmpInput in{s.robot_mass, Vec3(s.robot_com, 0, s.robot_com_height), Vec3(s.robot_com_acc, 0, 0),
              {Vec3(spring, 0, -s.load_mass * kGravity), Vec3(s.load_position, 0, s.load_height)}};
  EXPECT_NEAR(zmp_passive_interface(s), zmp_planar(in).x(), kTol);
}

TEST(Zmp, IncrementalPassiveInterface) {
  EXPECT_NEAR(zmp_passive_interface_increment(2.5, 29.0, 0.35, 300.0, 12.0, 0.01, 0.1),
              (2.5 * 9.81 * 0.01 + 0.35 * (300.0 * 0.01 + 12.0 * 0.1)) / (29.0 * 9.81), kTol);
}

TEST(Zmp, UnloadedGroundGivesNaN) {
  ZmpInput in = still(10.0, Vec3::Zero());
  in.external = {Vec3(0, 0, 98.1), Vec3::Zero()};
  EXPECT_TRUE(std::isnan(zmp_planar(in).x()));
  EXPECT_TRUE(std::isnan(zmp_general(in, Vec3::Zero(), Vec3::UnitZ()).x()));
}

}  // namespace
}  // namespace zimp
