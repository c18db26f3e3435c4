// The operator's terminal (`zimp operator`): what each key sends, and what the status line shows
// of the bus.
#include <gtest/gtest.h>

#include <cmath>

#include "zimp/deploy/operator_console.hpp"

namespace zimp::deploy {
namespace {

aliengo_state_t state_at(int64_t utime, double roll_rad) {
  aliengo_state_t s{};
  s.utime = utime;
  s.base_orientation[0] = std::cos(roll_rad / 2);
  s.base_orientation[1] = std::sin(roll_rad / 2);
  s.base_position[2] = 0.35;
  return s;
}

TEST(OperatorConsole, KeysSendStartStopAndEstopNumberedAtTheLastStatesTime) {
  EXPECT_EQ(operator_key('e'), OperatorKey::Estop);
  EXPECT_EQ(operator_key(' '), OperatorKey::Estop);
  EXPECT_EQ(operator_key('s'), OperatorKey::Start);
  EXPECT_EQ(operator_key('x'), OperatorKey::Stop);
  EXPECT_EQ(operator_key('q'), OperatorKey::Quit);
  EXPECT_EQ(operator_key('E'), OperatorKey::None);  // an unknown key sends nothing

  OperatorStatus s;
  observe_state(s, state_at(2'500'000, 0.0));
  const auto start = teleop_for(s, OperatorKey::Start, Eigen::Vector3d(0.1, 0.0, 0.2));
  ASSERT_TRUE(start);
  EXPECT_EQ(start->command, int8_t{teleop_t::COMMAND_START});
  EXPECT_EQ(start->utime, 2'500'000);
  EXPECT_EQ(start->seq, 0);
  EXPECT_DOUBLE_EQ(start->base_velocity[2], 0.2);
  const auto estop = teleop_for(s, OperatorKey::Estop, Eigen::Vector3d(0.1, 0.0, 0.2));
  ASSERT_TRUE(estop);
  EXPECT_EQ(estop->command, int8_t{teleop_t::COMMAND_ESTOP});
  EXPECT_EQ(estop->seq, 1);
  EXPECT_EQ(estop->base_velocity[0], 0.0);  // only a start carries a velocity
  EXPECT_FALSE(teleop_for(s, OperatorKey::Quit, Eigen::Vector3d::Zero()));
  EXPECT_EQ(s.teleop_sent, 2);
}

TEST(OperatorConsole, StatusLineShowsModeTiltMarginAndTheSupervisorsFault) {
  OperatorStatus s;
  EXPECT_EQ(status_line(s).rfind("waiting for ALIENGO_STATE", 0), 0u);
  observe_state(s, state_at(12'340'000, 0.1));
  aliengo_command_t c{};
  c.mode = aliengo_command_t::MODE_WALK;
  observe_command(s, c);
  plan_t p{};
  p.n_nodes = 1;
  p.margin = {0.062};
  observe_plan(s, p);
  event_t e{};
  e.source = "zimp-bridge";
  e.kind = "supervisor_fault";
  e.text = "stale_command: no command for 0.035 s";
  observe_event(s, e);
  const std::string line = status_line(s);
  EXPECT_NE(line.find("t 12.34 s | WALK | roll 5.7 pitch 0.0 deg | z 0.35 m"), std::string::npos) << line;
  EXPECT_NE(line.find("margin 0.062 m"), std::string::npos) << line;
  EXPECT_NE(line.find("FAULT stale_command"), std::string::npos) << line;
  // A state the terminal cannot read leaves the last one shown.
  aliengo_state_t bad = state_at(12'400'000, 0.0);
  bad.base_orientation[0] = std::nan("");
  observe_state(s, bad);
  EXPECT_EQ(s.state_utime, 12'340'000);
}

TEST(OperatorConsole, StatusLineShowsTheRecordersStatus) {
  OperatorStatus s;
  observe_state(s, state_at(1'000'000, 0.0));
  EXPECT_NE(status_line(s).find("| rec: no status"), std::string::npos) << status_line(s);
  event_t e{};
  e.source = "zimp-record";
  e.kind = "recorder_status";
  e.text = "1234 events, 5.6 MB, 0 dropped, 0 missing";
  observe_recorder(s, e);
  EXPECT_NE(status_line(s).find("| rec 1234 events, 5.6 MB, 0 dropped, 0 missing"), std::string::npos) << status_line(s);
  EXPECT_EQ(status_line(s).find("silent"), std::string::npos);
  s.recorder_silent_s = 4.2;  // the terminal's clock: nothing heard for 4.2 s
  EXPECT_NE(status_line(s).find("0 missing (silent 4 s)"), std::string::npos) << status_line(s);
  e.kind = "recorder_stopped";
  e.text = "1300 events, 5.9 MB, 0 dropped, 0 missing, STOPPED: disk quota reached";
  observe_recorder(s, e);
  EXPECT_NE(status_line(s).find("| REC STOPPED 1300 events"), std::string::npos) << status_line(s);
  EXPECT_EQ(s.recorder_silent_s, 0.0);
}

}  // namespace
}  // namespace zimp::deploy
