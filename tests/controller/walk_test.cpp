// The controller closed around the MuJoCo plant: it walks (short runs; the 60 s sessions are the
// controller_walk command, README "Walking in the simulator").
#include <gtest/gtest.h>

#include "closed_loop.hpp"
#include "controller_fixtures.hpp"

namespace zimp::test {
namespace {

// Upright the whole way at the commanded 0.1 m/s (walking starts 1 s after the command, four feet
// down, and the speed is measured from 2 s).
void expect_walked_forward(const WalkResult& r) {
  EXPECT_FALSE(r.fell) << r.safe_mode << " at " << r.fell_at_s << " s";
  EXPECT_EQ(r.solve_failures, 0);
  EXPECT_NEAR(r.mean_forward_speed, 0.1, 0.03);
  EXPECT_LT(r.max_abs_roll_deg, 10.0);
  EXPECT_LT(r.max_abs_pitch_deg, 10.0);
  EXPECT_GT(r.min_base_height, 0.28);
}

TEST(ClosedLoopWalk, BackDiagonalCrawlWithTheArmAndTwoKilogramsWalksForward) {
  WalkRun run;
  run.gait_file = "gait_back_diagonal_crawl_df08.yaml";
  run.duration_s = 5.0;
  const WalkResult r = run_walk(stock_controller(run.gait_file), run);
  expect_walked_forward(r);
}

// The circular crawl at the lab's duty 0.8 with the heaviest payload of the paper's springs (3.5 kg):
// the static ZMP sits well ahead of the trunk and the nominal knows only the arm's static weight.
TEST(ClosedLoopWalk, CircularCrawlWithThreeAndAHalfKilogramsWalksForward) {
  WalkRun run;
  run.gait_file = "gait_circular_crawl_df08.yaml";
  run.payload_kg = 3.5;
  run.duration_s = 6.0;
  const WalkResult r = run_walk(stock_controller(run.gait_file), run);
  expect_walked_forward(r);
}

// With 5 kg both crawls walk at 0.1 m/s within 10 % (controller/README.md's 60 s table). The
// circular one fell at 6.6 s with footholds clamped to 0.17 m of the planned hip (swing.max_reach).
TEST(ClosedLoopWalk, BothCrawlsWalkWithFiveKilograms) {
  for (const char* gait : {"gait_back_diagonal_crawl_df08.yaml", "gait_circular_crawl_df08.yaml"}) {
    WalkRun run;
    run.gait_file = gait;
    run.payload_kg = 5.0;
    run.duration_s = 12.0;
    const WalkResult r = run_walk(stock_controller(run.gait_file), run);
    EXPECT_FALSE(r.fell) << gait << ": " << r.safe_mode << " at " << r.fell_at_s << " s";
    EXPECT_NEAR(r.mean_forward_speed, 0.1, 0.01) << gait;
  }
}

// Duty 0.7, the spectra's gait (Fig. 5c-d): the back-diagonal crawl fell at 2.6 s with the ZMP rows
// 0.05 m inside every support (its first one-side two-leg phase), and the circular one with 5 kg
// at 3.3 s; with the rows at mpc.zmp_row_margin_two_leg (0) both walk (controller/README.md
// "Duty 0.7").
TEST(ClosedLoopWalk, BothCrawlsWalkAtDutyZeroPointSeven) {
  for (const auto& [gait, payload] : std::vector<std::pair<const char*, double>>{
           {"gait_back_diagonal_crawl_df07.yaml", 2.0}, {"gait_circular_crawl_df07.yaml", 5.0}}) {
    WalkRun run;
    run.gait_file = gait;
    run.payload_kg = payload;
    run.duration_s = 8.0;
    const WalkResult r = run_walk(stock_controller(run.gait_file), run);
    EXPECT_FALSE(r.fell) << gait << ": " << r.safe_mode << " at " << r.fell_at_s << " s";
    EXPECT_NEAR(r.mean_forward_speed, 0.1, 0.01) << gait;
  }
}

// The swing legs' weight and inertia feed-forward with a 0.0125 m touchdown depth, stock since
// 2026-12-22 (controller/README.md "Swing legs' weight and inertia"): the nominal MPC walks the
// underdamped arm with 8.75 kg, where the old pair (no feed-forward, 0.005 m) falls in its first
// steps, a lightly loaded rear foot sliding. Over 7.5-9.5 kg at three speeds the old pair's cliff
// is at 8.25 kg, this one's at 9.25.
TEST(ClosedLoopWalk, SwingLegsFeedforwardWalksTheUnderdampedArmFurther) {
  WalkRun run;
  run.gait_file = "gait_back_diagonal_crawl_df08.yaml";
  run.payload_kg = 8.75;
  run.regime = ArmRegime::UD;
  run.duration_s = 20.0;
  const controller::ControllerParams stock = stock_controller(run.gait_file);
  ASSERT_TRUE(stock.swing.gravity_feedforward);
  ASSERT_TRUE(stock.swing.inertia_feedforward);
  ASSERT_DOUBLE_EQ(stock.swing.touchdown_depth, 0.0125);
  const WalkResult r = run_walk(stock, run);
  EXPECT_FALSE(r.fell) << r.safe_mode << " at " << r.fell_at_s << " s";
  EXPECT_GT(r.mean_forward_speed, 0.08);

  controller::ControllerParams old = stock;  // and the stance legs as they were then
  old.swing.gravity_feedforward = false;
  old.swing.inertia_feedforward = false;
  old.swing.touchdown_depth = 0.005;
  old.stance.gains.kd = Vec3(1, 1, 1);
  old.stance.damping_compensation = false;
  const WalkResult o = run_walk(old, run);
  EXPECT_TRUE(o.fell);
  EXPECT_LT(o.fell_at_s, 6.0);
}

// The damping campaign's heaviest CD and OD sessions on flat ground (checks/README.md "Fig. 7"):
// with roll and pitch weights 300 the nominal fell at 6.4 s (CD) and 15.8 s (OD) here, a roll
// that grew over three swings while the 8 kg load swung on the arm's yaw joint.
TEST(ClosedLoopWalk, CriticallyAndOverDampedArmsWalkWithEightKilograms) {
  for (const ArmRegime regime : {ArmRegime::CD, ArmRegime::OD}) {
    WalkRun run;
    run.gait_file = "gait_back_diagonal_crawl_df08.yaml";
    run.payload_kg = 8.0;
    run.regime = regime;
    run.duration_s = 20.0;
    const WalkResult r = run_walk(stock_controller(run.gait_file), run);
    EXPECT_FALSE(r.fell) << (regime == ArmRegime::CD ? "cd" : "od") << ": " << r.safe_mode << " at " << r.fell_at_s << " s";
    EXPECT_GT(r.mean_forward_speed, 0.08);
  }
}

// Backward: the crawl's sequence as seen walking backward (GaitClock::direction); with the forward
// order this walk fell 1.5 s after its first lift-off.
TEST(ClosedLoopWalk, BackDiagonalCrawlWalksBackward) {
  WalkRun run;
  run.gait_file = "gait_back_diagonal_crawl_df08.yaml";
  run.speed = -0.1;
  run.duration_s = 5.0;
  const WalkResult r = run_walk(stock_controller(run.gait_file), run);
  EXPECT_FALSE(r.fell) << r.safe_mode << " at " << r.fell_at_s << " s";
  EXPECT_EQ(r.solve_failures, 0);
  EXPECT_NEAR(r.mean_forward_speed, -0.1, 0.03);
  EXPECT_LT(r.max_abs_roll_deg, 10.0);
  EXPECT_LT(r.max_abs_pitch_deg, 10.0);
}

// Turning in place at the lab's 0.2 rad/s, each way (the sway's longer lead, mpc.sway_lead_turn_s:
// with sway_lead_s this turn fell 3.7 s after its start).
TEST(ClosedLoopWalk, BackDiagonalCrawlTurnsInPlaceBothWays) {
  for (double yaw_rate : {0.2, -0.2}) {
    WalkRun run;
    run.gait_file = "gait_back_diagonal_crawl_df08.yaml";
    run.speed = 0.0;
    run.yaw_rate = yaw_rate;
    run.duration_s = 8.0;
    const WalkResult r = run_walk(stock_controller(run.gait_file), run);
    EXPECT_FALSE(r.fell) << yaw_rate << ": " << r.safe_mode << " at " << r.fell_at_s << " s";
    EXPECT_NEAR(r.mean_yaw_rate, yaw_rate, 0.04) << yaw_rate;
    EXPECT_LT(std::abs(r.mean_forward_speed), 0.02);
    EXPECT_LT(std::abs(r.mean_lateral_speed), 0.02);
  }
}

// Sideways, each way: the sequence as seen stepping to that side.
TEST(ClosedLoopWalk, BackDiagonalCrawlWalksSidewaysBothWays) {
  for (double side : {0.05, -0.05}) {
    WalkRun run;
    run.gait_file = "gait_back_diagonal_crawl_df08.yaml";
    run.speed = 0.0;
    run.lateral_speed = side;
    run.duration_s = 5.0;
    const WalkResult r = run_walk(stock_controller(run.gait_file), run);
    EXPECT_FALSE(r.fell) << side << ": " << r.safe_mode << " at " << r.fell_at_s << " s";
    EXPECT_EQ(r.solve_failures, 0);
    EXPECT_NEAR(r.mean_lateral_speed, side, 0.02) << side;
    EXPECT_LT(r.max_abs_roll_deg, 10.0);
  }
}

// The ARMPC (controller_armpc.yaml): the same walk with the arm's joints in the MPC's state.
TEST(ClosedLoopWalk, ArmpcWalksTheBackDiagonalCrawlWithTwoKilograms) {
  WalkRun run;
  run.gait_file = "gait_back_diagonal_crawl_df08.yaml";
  run.duration_s = 5.0;
  const controller::ControllerParams params =
      controller::load_controller_params(stock_config("controller_armpc.yaml"), "", stock_config(run.gait_file));
  ASSERT_EQ(params.mpc.model, controller::MpcModel::Armpc);
  const WalkResult r = run_walk(params, run);
  expect_walked_forward(r);
}

}  // namespace
}  // namespace zimp::test
