// The swing path and what the swing legs' inertia feed-forward takes from it
// (zimp/controller/swing.hpp; controller/README.md "Swing legs' weight and inertia").
#include <gtest/gtest.h>

#include "controller_fixtures.hpp"
#include "zimp/controller/swing.hpp"
#include "zimp/core/leg_kinematics.hpp"

namespace zimp::test {
namespace {

// The path's acceleration is its velocity's derivative (a central difference in time), and zero
// where the path is held before lift-off and after the swing.
TEST(Swing, ThePathsAccelerationIsItsVelocitysDerivative) {
  const Vec3 liftoff(0.2, -0.13, 0.0265), foothold(0.34, -0.12, 0.0265);
  constexpr double apex = 0.08, depth = 0.0125, duration = 0.4, h = 1e-6;
  for (const double phase : {0.0, 0.1, 0.3, 0.5, 0.77, 1.0}) {
    const controller::SwingPoint at = controller::swing_point(liftoff, foothold, apex, depth, phase, duration);
    const double lo = std::max(0.0, phase - h / duration), hi = std::min(1.0, phase + h / duration);
    const Vec3 dv = (controller::swing_point(liftoff, foothold, apex, depth, hi, duration).velocity -
                     controller::swing_point(liftoff, foothold, apex, depth, lo, duration).velocity) /
                    ((hi - lo) * duration);
    EXPECT_LT((at.acceleration - dv).norm(), 1e-3 * std::max(1.0, dv.norm())) << phase;  // one-sided at the ends
  }
  // Accelerations of a crawl's swing: metres per second squared, not tenths.
  EXPECT_GT(controller::swing_point(liftoff, foothold, apex, depth, 0.5, duration).acceleration.z(), -20.0);
  EXPECT_LT(controller::swing_point(liftoff, foothold, apex, depth, 0.5, duration).acceleration.z(), -5.0);
  EXPECT_EQ(controller::swing_point(liftoff, foothold, apex, depth, 1.5, duration).acceleration, Vec3::Zero());
}

// joint_acceleration_for_foot inverts the foot's acceleration: along q(t) = q + qd t + qdd t^2 / 2
// the foot's second difference in time is what it takes to give back qdd.
TEST(Swing, JointAccelerationGivesTheFootItsAcceleration) {
  const RobotParams r = stock_controller().robot;
  const Vec3 q(0.05, 0.8, -1.5), qd(0.4, -1.8, 3.1), qdd(-3.0, 25.0, -40.0);
  constexpr double h = 1e-4;
  for (int i = 0; i < kNumLegs; ++i) {
    const Leg leg = static_cast<Leg>(i);
    const auto foot = [&](double t) { return leg_foot_position(r, leg, q + qd * t + 0.5 * qdd * t * t); };
    const Vec3 acc = (foot(h) - 2 * foot(0) + foot(-h)) / (h * h);
    const Vec3 got = controller::joint_acceleration_for_foot(r, leg, q, qd, acc);
    EXPECT_LT((got - qdd).norm(), 1e-4 * qdd.norm()) << i << ": " << got.transpose();
  }
  // A stretched leg (singular J): no acceleration rather than a huge one.
  EXPECT_EQ(controller::joint_acceleration_for_foot(r, Leg::FR, Vec3(0, 0, 0), qd, Vec3(1, 2, 3)), Vec3::Zero());
}

}  // namespace
}  // namespace zimp::test
