// The controller closed around the MuJoCo plant: it walks (short runs; the 60 s sessions are the
// controller_walk command, README "Walking in the simulator").
#include <gtest/gtest.h>

#include "closed_loop.hpp"
#include "controller_fixtures.hpp"

namespace zimp::test {
namespace {

TEST(ClosedLoopWalk, BackDiagonalCrawlWithTheArmAndTwoKilogramsWalksForward) {
  WalkRun run;
  run.gait_file = "gait_back_diagonal_crawl_df08.yaml";
  run.duration_s = 5.0;
  const WalkResult r = run_walk(stock_controller(run.gait_file), run);
  EXPECT_FALSE(r.fell) << r.safe_mode << " at " << r.fell_at_s << " s";
  EXPECT_EQ(r.solve_failures, 0);
  // Walking starts 1 s after the command (four feet down) and the speed is measured from 2 s.
  EXPECT_NEAR(r.mean_forward_speed, 0.1, 0.03);
  EXPECT_LT(r.max_abs_roll_deg, 10.0);
  EXPECT_LT(r.max_abs_pitch_deg, 10.0);
  EXPECT_GT(r.min_base_height, 0.28);
}

// The circular crawl at duty 0.7 lifts both front feet together for 0.1 s; with 5 kg on the arm the
// static ZMP sits 12 cm ahead of the trunk. This fell 2.3 s into the walk when the sway aimed the
// static ZMP at the rear pair (the body ran back out of the front foot's reach).
TEST(ClosedLoopWalk, CircularCrawlDutySevenTenthsWithFiveKilogramsWalksThroughTheFrontPairSwing) {
  WalkRun run;
  run.gait_file = "gait_circular_crawl_df07.yaml";
  run.payload_kg = 5.0;
  run.duration_s = 6.0;
  const WalkResult r = run_walk(stock_controller(run.gait_file), run);
  EXPECT_FALSE(r.fell) << r.safe_mode << " at " << r.fell_at_s << " s";
  EXPECT_EQ(r.solve_failures, 0);
  EXPECT_GT(r.mean_forward_speed, 0.05);
  EXPECT_LT(r.max_abs_roll_deg, 12.0);
  EXPECT_LT(r.max_abs_pitch_deg, 12.0);
  EXPECT_GT(r.min_base_height, 0.28);
}

}  // namespace
}  // namespace zimp::test
