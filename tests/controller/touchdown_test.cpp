// Contact from the feet's flags against the gait's schedule (zimp/controller/walk_contacts.hpp):
// early and late touchdown.
#include <gtest/gtest.h>

#include "controller_fixtures.hpp"
#include "zimp/controller/walk_contacts.hpp"

namespace zimp::test {
namespace {

using controller::Contacts;
using controller::WalkState;

constexpr double kTick = 0.002;

struct Touchdowns : ::testing::Test {
  controller::ControllerParams p = stock_controller("gait_back_diagonal_crawl_df08.yaml");
  WalkState w;
  // FL lifts off first, at the start; its swing lasts (1 - 0.8) / 0.5 Hz = 0.4 s.
  const double swing_s = (1.0 - p.gait.duty_factor) / p.gait.step_frequency_hz;
  static constexpr std::size_t kFl = static_cast<std::size_t>(Leg::FL);

  Touchdowns() {
    w.clock.start_time = 0.0;
    w.contacts = {true, true, true, true};
  }
  // One tick at t: the feet report `reported`; returns the contacts the tick acts on (and keeps
  // them as the last tick's, as walk_tick does).
  Contacts tick(double t, const Contacts& reported) {
    w.contacts = controller::sensed_contacts(p, w, controller::contacts_at(p.gait, w.clock, t), reported, t);
    return w.contacts;
  }
  static Contacts all_down() { return {true, true, true, true}; }
  static Contacts fl_up() {
    Contacts c = all_down();
    c[kFl] = false;
    return c;
  }
};

TEST_F(Touchdowns, OnScheduleTheScheduleIsWhatTheTickActsOn) {
  for (double t = 0.0; t < 2.0 * swing_s; t += kTick) {
    const Contacts scheduled = controller::contacts_at(p.gait, w.clock, t);
    EXPECT_EQ(tick(t, scheduled), scheduled) << "t " << t;
  }
}

TEST_F(Touchdowns, AFootDownInTheSecondHalfOfItsSwingIsInStanceForTheRestOfIt) {
  ASSERT_DOUBLE_EQ(p.swing.early_touchdown_phase, 0.5);
  EXPECT_FALSE(tick(0.0, fl_up())[kFl]);  // lift-off
  EXPECT_FALSE(tick(0.3 * swing_s, all_down())[kFl]) << "down in the first half: a scuff, still swinging";
  EXPECT_FALSE(tick(0.5 * swing_s - kTick, fl_up())[kFl]);
  EXPECT_TRUE(tick(0.8 * swing_s, all_down())[kFl]) << "down at 0.8 of the swing: in stance";
  ASSERT_TRUE(w.early_swing_start[kFl].has_value());
  EXPECT_TRUE(tick(0.9 * swing_s, fl_up())[kFl]) << "a bounce after an early touchdown is not a lift-off";
  EXPECT_TRUE(tick(swing_s + kTick, all_down())[kFl]) << "the schedule's stance";
  EXPECT_FALSE(w.early_swing_start[kFl].has_value());
}

TEST_F(Touchdowns, EarlyTouchdownOffAtPhaseOne) {
  p.swing.early_touchdown_phase = 1.0;
  tick(0.0, fl_up());
  EXPECT_FALSE(tick(0.95 * swing_s, all_down())[kFl]);
}

TEST_F(Touchdowns, AFootNotDownWhenItsSwingEndsReachesDownUntilItIs) {
  tick(0.0, fl_up());
  tick(0.5 * swing_s, fl_up());
  const double td = swing_s + kTick;  // the schedule's stance
  EXPECT_FALSE(tick(td, fl_up())[kFl]) << "late: still swinging";
  ASSERT_TRUE(w.late_since[kFl].has_value());
  EXPECT_DOUBLE_EQ(*w.late_since[kFl], td);
  EXPECT_FALSE(tick(td + 0.05, fl_up())[kFl]);
  EXPECT_TRUE(tick(td + 0.06, all_down())[kFl]) << "down: stance";
  EXPECT_FALSE(w.late_since[kFl].has_value());
  EXPECT_TRUE(tick(td + 0.07, fl_up())[kFl]) << "a stance foot stays in stance whatever it reports";
}

TEST_F(Touchdowns, ALateFootIsInStanceAfterTheLongestWaitEvenIfItNeverReportsContact) {
  ASSERT_DOUBLE_EQ(p.swing.late_touchdown_max_s, 0.1);
  tick(0.0, fl_up());
  const double td = swing_s + kTick;
  EXPECT_FALSE(tick(td, fl_up())[kFl]);
  EXPECT_FALSE(tick(td + 0.1 - kTick, fl_up())[kFl]);
  EXPECT_TRUE(tick(td + 0.1, fl_up())[kFl]) << "a sensor that never reports contact does not stop the gait";
  EXPECT_FALSE(w.late_since[kFl].has_value());
}

TEST_F(Touchdowns, ALateFootReachesDownFromTheEndOfItsSwing) {
  controller::SwingLeg leg;
  leg.liftoff = Vec3(0.0, 0.1, 0.0);
  leg.foothold = Vec3(0.1, 0.1, 0.0);
  const controller::SwingPoint end =
      controller::swing_point(leg.liftoff, leg.foothold, p.gait.swing_apex_m, p.swing.touchdown_depth, 1.0, swing_s);
  const controller::SwingPoint at0 = controller::late_reach_point(p, leg, 0.0);
  const controller::SwingPoint at50 = controller::late_reach_point(p, leg, 0.05);
  EXPECT_NEAR((at0.position - end.position).norm(), 0.0, 1e-12);
  EXPECT_NEAR(at50.position.z(), end.position.z() - 0.05 * p.swing.late_reach_speed, 1e-12);
  EXPECT_NEAR(at50.velocity.z(), -p.swing.late_reach_speed, 1e-12);
  EXPECT_NEAR((at50.position - end.position).head<2>().norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace zimp::test
