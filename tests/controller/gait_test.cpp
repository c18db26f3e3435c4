// The gait schedule: which feet are down at each phase, for both crawls and both duty factors.
#include <gtest/gtest.h>

#include "zimp/controller/gait.hpp"

namespace zimp::controller {
namespace {

GaitParams crawl(GaitType type, double duty) {
  GaitParams g;
  g.type = type;
  g.step_frequency_hz = 0.5;
  g.duty_factor = duty;
  g.swing_apex_m = 0.08;
  return g;
}

// "1" = in contact, legs in FR, FL, RR, RL order.
std::string pattern(const GaitParams& g, const GaitClock& c, double t) {
  std::string s;
  for (bool b : contacts_at(g, c, t)) s += b ? '1' : '0';
  return s;
}

const GaitClock kFromZero{0.0, std::numeric_limits<double>::infinity()};

TEST(Gait, BackDiagonalSwingOrderIsLfRhRfLh) {
  const GaitParams g = crawl(GaitType::BackDiagonalCrawl, 0.8);  // swings 0.4 s, lift-offs every 0.5 s
  EXPECT_EQ(pattern(g, kFromZero, 0.2), "1011");   // LF = FL swings first
  EXPECT_EQ(pattern(g, kFromZero, 0.45), "1111");  // four-foot support between swings
  EXPECT_EQ(pattern(g, kFromZero, 0.7), "1101");   // RH = RR
  EXPECT_EQ(pattern(g, kFromZero, 1.2), "0111");   // RF = FR
  EXPECT_EQ(pattern(g, kFromZero, 1.7), "1110");   // LH = RL
  EXPECT_EQ(pattern(g, kFromZero, 2.2), "1011");   // next cycle
}

TEST(Gait, ReversedSequenceRunsTheCycleBackwardFromARearLeg) {
  // Walking backward: the forward cycle mirrored front to back.
  GaitClock backward = kFromZero;
  backward.direction = StepDirection::Backward;
  const GaitParams diagonal = crawl(GaitType::BackDiagonalCrawl, 0.8);
  EXPECT_EQ(pattern(diagonal, backward, 0.2), "1110");  // LH = RL first
  EXPECT_EQ(pattern(diagonal, backward, 0.45), "1111");
  EXPECT_EQ(pattern(diagonal, backward, 0.7), "0111");  // RF
  EXPECT_EQ(pattern(diagonal, backward, 1.2), "1101");  // RH
  EXPECT_EQ(pattern(diagonal, backward, 1.7), "1011");  // LF
  const GaitParams circular = crawl(GaitType::CircularCrawl, 0.8);
  EXPECT_EQ(pattern(circular, backward, 0.2), "1110");  // LH
  EXPECT_EQ(pattern(circular, backward, 0.7), "1101");  // RH
  EXPECT_EQ(pattern(circular, backward, 1.2), "0111");  // RF
  EXPECT_EQ(pattern(circular, backward, 1.7), "1011");  // LF
}

TEST(Gait, SidewaysTheLegsLeadingTheStepGoFirst) {
  // Left: the forward sequence LF, RH, RF, LH of a robot turned a quarter to the left.
  GaitClock left = kFromZero;
  left.direction = StepDirection::Left;
  const GaitParams diagonal = crawl(GaitType::BackDiagonalCrawl, 0.8);
  EXPECT_EQ(pattern(diagonal, left, 0.2), "1110");  // LH
  EXPECT_EQ(pattern(diagonal, left, 0.7), "0111");  // RF
  EXPECT_EQ(pattern(diagonal, left, 1.2), "1011");  // LF
  EXPECT_EQ(pattern(diagonal, left, 1.7), "1101");  // RH
  GaitClock right = kFromZero;
  right.direction = StepDirection::Right;
  EXPECT_EQ(pattern(diagonal, right, 0.2), "0111");  // RF
  EXPECT_EQ(pattern(diagonal, right, 0.7), "1110");  // LH
  EXPECT_EQ(pattern(diagonal, right, 1.2), "1101");  // RH
  EXPECT_EQ(pattern(diagonal, right, 1.7), "1011");  // LF
}

TEST(Gait, CircularSwingOrderIsLfRfRhLh) {
  const GaitParams g = crawl(GaitType::CircularCrawl, 0.8);
  EXPECT_EQ(pattern(g, kFromZero, 0.2), "1011");  // LF
  EXPECT_EQ(pattern(g, kFromZero, 0.7), "0111");  // RF
  EXPECT_EQ(pattern(g, kFromZero, 1.2), "1101");  // RH
  EXPECT_EQ(pattern(g, kFromZero, 1.7), "1110");  // LH
}

TEST(Gait, DutyPointEightHasAtMostOneSwingLeg) {
  for (GaitType type : {GaitType::BackDiagonalCrawl, GaitType::CircularCrawl}) {
    const GaitParams g = crawl(type, 0.8);
    double four_foot = 0;
    for (int k = 0; k < 4000; ++k) {
      const double t = 2.0 + k * 0.001;  // one full cycle in steady state
      int down = 0;
      for (bool b : contacts_at(g, kFromZero, t)) down += b;
      EXPECT_GE(down, 3) << "t " << t;
      if (down == 4) four_foot += 0.001;
    }
    EXPECT_NEAR(four_foot, 4 * 0.1 * 2, 0.01);  // 0.1 s between each of the 4 swings, over 2 cycles
  }
}

TEST(Gait, DutyPointSevenHasTwoLegSwingOverlapsOfOneTenthSecond) {
  for (GaitType type : {GaitType::BackDiagonalCrawl, GaitType::CircularCrawl}) {
    const GaitParams g = crawl(type, 0.7);
    double two_feet = 0, four_feet = 0;
    for (int k = 0; k < 2000; ++k) {
      const double t = 2.0 + (k + 0.5) * 0.001;  // one cycle
      int down = 0;
      for (bool b : contacts_at(g, kFromZero, t)) down += b;
      EXPECT_GE(down, 2);
      two_feet += down == 2 ? 0.001 : 0;
      four_feet += down == 4 ? 0.001 : 0;
    }
    EXPECT_NEAR(two_feet, 0.4, 0.005);  // 0.1 s after each of the 4 lift-offs
    EXPECT_NEAR(four_feet, 0.0, 1e-9);
  }
  // Back-diagonal at duty 0.7: while LF (FL) ends its swing, RH (RR) has started: FR and RL carry.
  EXPECT_EQ(pattern(crawl(GaitType::BackDiagonalCrawl, 0.7), kFromZero, 0.55), "1001");
  // Circular at duty 0.7: LF and RF overlap: the hind feet carry.
  EXPECT_EQ(pattern(crawl(GaitType::CircularCrawl, 0.7), kFromZero, 0.55), "0011");
}

TEST(Gait, SmoothStartLiftsEachLegOnlyAtItsOwnFirstSlot) {
  const GaitParams g = crawl(GaitType::BackDiagonalCrawl, 0.7);
  const GaitClock c{10.0, std::numeric_limits<double>::infinity()};
  EXPECT_EQ(pattern(g, c, 9.9), "1111");
  // In steady state RL (LH, offset 3/4) would still be swinging at phase 0; at the start it is not.
  EXPECT_EQ(pattern(g, c, 10.01), "1011");
  EXPECT_EQ(pattern(g, kFromZero, 4.01), "1010");
}

TEST(Gait, StopLetsSwingsFinishAndStartsNoNewOne) {
  const GaitParams g = crawl(GaitType::BackDiagonalCrawl, 0.8);
  const GaitClock c{0.0, 0.6};  // stop during RR's swing (0.5 .. 0.9)
  EXPECT_EQ(pattern(g, c, 0.8), "1101");  // RR finishes
  EXPECT_FALSE(gait_finished(g, c, 0.8));
  EXPECT_EQ(pattern(g, c, 1.2), "1111");  // FR would lift at 1.0: it does not
  EXPECT_TRUE(gait_finished(g, c, 1.2));
  EXPECT_EQ(next_liftoff(g, c, Leg::FR, 0.7), std::numeric_limits<double>::infinity());
}

TEST(Gait, SwingPhaseRunsFromZeroToOne) {
  const GaitParams g = crawl(GaitType::BackDiagonalCrawl, 0.7);
  const LegTiming a = leg_timing(g, kFromZero, Leg::FL, 0.0);
  const LegTiming b = leg_timing(g, kFromZero, Leg::FL, 0.3);
  EXPECT_FALSE(a.contact);
  EXPECT_NEAR(a.swing_phase, 0.0, 1e-6);
  EXPECT_NEAR(b.swing_phase, 0.5, 1e-6);
  EXPECT_NEAR(b.swing_duration, 0.6, 1e-12);
  EXPECT_TRUE(leg_timing(g, kFromZero, Leg::FL, 0.6).contact);  // touchdown at 0.6 s
  EXPECT_NEAR(next_liftoff(g, kFromZero, Leg::FR, 0.1), 1.0, 1e-9);
  EXPECT_TRUE(contacts_at(crawl(GaitType::Stand, 0.7), kFromZero, 0.2)[1]);
}

}  // namespace
}  // namespace zimp::controller
