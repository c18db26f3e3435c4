// The bridge's safety supervisor (deploy/supervisor.hpp) as a step function: each fault, each
// clamp, the soft start, and the way down (damping, lying down, down), on the stock config.
#include <gtest/gtest.h>

#include <optional>

#include <cmath>
#include <cstring>
#include <utility>
#include <limits>

#include "zimp/common/config_files.hpp"
#include "zimp/common/files.hpp"
#include "zimp/core/config.hpp"
#include "zimp/deploy/supervisor.hpp"

namespace zimp::test {
namespace {

using deploy::SupervisorMode;

std::string config(const std::string& name) { return std::string(ZIMP_SOURCE_DIR) + "/datasets/configs/" + name; }

RobotParams robot() { return load_robot_config(config("aliengo.yaml")); }

deploy::SupervisorParams stock() {
  return deploy::parse_supervisor_config(read_text_file(config("supervisor.yaml")), "supervisor.yaml", robot());
}

constexpr int64_t kTick = 2000;  // us

aliengo_state_t standing(int64_t seq) {
  aliengo_state_t s{};
  s.utime = seq * kTick;
  s.seq = seq;
  s.imu_orientation[0] = 1.0;
  s.base_orientation[0] = 1.0;
  s.imu_accel[2] = 9.81;
  for (int j = 0; j < 12; ++j) {
    s.q[j] = j % 3 == 0 ? 0.0 : (j % 3 == 1 ? 0.9 : -1.8);
    s.dq[j] = 1e-4 * static_cast<double>(seq % 7) + 1e-5 * j;  // a live robot's joints are never bit-identical
  }
  s.n_inputs = 0;
  return s;
}

aliengo_command_t holding(int64_t seq) {
  aliengo_command_t c{};
  c.utime = seq * kTick;
  c.seq = seq;
  c.mode = aliengo_command_t::MODE_STAND;
  const aliengo_state_t s = standing(seq);
  for (int j = 0; j < 12; ++j) {
    c.q_des[j] = s.q[j];
    c.kp[j] = 60.0;
    c.kd[j] = 2.0;
    c.tau_ff[j] = 1.0;
  }
  c.n_inputs = 0;
  return c;
}

// A robot and a controller each ticking every 2 ms, and the supervisor over them.
struct Loop {
  deploy::SupervisorParams p = stock();
  deploy::SupervisorState s;
  int64_t tick = 0;
  aliengo_state_t state = standing(0);
  aliengo_command_t command = holding(0);
  int64_t state_at = 0, command_at = 0;
  bool send_states = true, send_commands = true, estop = false;
  bool freeze = false;  // states go on arriving (new seq, utime) with the same sensors
  bool old_answers = false;  // commands go on arriving, answering the same old state
  int skip_ticks = 0;        // the next tick comes this many ticks late
  std::vector<deploy::SupervisorEvent> events;

  deploy::SupervisorOutput step() {
    tick += 1 + std::exchange(skip_ticks, 0);
    const int64_t now = tick * kTick;
    if (send_states) {
      const aliengo_state_t next = standing(tick);
      if (!freeze) std::copy(next.dq, next.dq + 12, state.dq);
      state.seq = next.seq;
      state.utime = next.utime;
      state_at = now;
    }
    if (send_commands) {
      command.seq = tick;
      if (!old_answers) command.utime = now;
      command_at = now;
    }
    deploy::SupervisorInput in;
    in.now_us = now;
    in.state = &state;
    in.state_received_us = state_at;
    in.command = &command;
    in.command_received_us = command_at;
    in.estop = estop;
    deploy::SupervisorOutput out = deploy::supervisor_step(p, s, in);
    events.insert(events.end(), out.events.begin(), out.events.end());
    return out;
  }
  void run(int ticks) {
    for (int i = 0; i < ticks; ++i) step();
  }
  std::string fault_text() const {
    for (const auto& e : events) {
      if (e.kind == "fault") return e.text;
    }
    return "";
  }
};

// Every foot down and the IMU's specific force turned sideways by g: tipping over the left feet.
void tip_sideways(aliengo_state_t& s) {
  for (auto& c : s.foot_contact) c = 1;
  s.imu_accel[1] = 9.81;
}

bool finite_command(const aliengo_command_t& c) {
  for (int j = 0; j < 12; ++j) {
    for (double v : {c.q_des[j], c.dq_des[j], c.kp[j], c.kd[j], c.tau_ff[j]}) {
      if (!std::isfinite(v)) return false;
    }
  }
  return true;
}

TEST(SupervisorConfig, StockParsesAndEveryKeyIsChecked) {
  const deploy::SupervisorParams p = stock();
  EXPECT_DOUBLE_EQ(p.command_timeout_s, 0.02);
  EXPECT_EQ(p.frozen_state_ticks, 25);
  const std::string text = read_text_file(config("supervisor.yaml"));
  const auto error_of = [&](const std::string& yaml) -> std::string {
    try {
      deploy::parse_supervisor_config(yaml, "s.yaml", robot());
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of(text + "  comand_timeout_s: 1\n").find("did you mean"), std::string::npos);
  std::string missing = text;
  missing.erase(missing.find("  soft_start_s"), missing.find('\n', missing.find("  soft_start_s")) - missing.find("  soft_start_s") + 1);
  EXPECT_NE(error_of(missing).find("supervisor.soft_start_s"), std::string::npos) << error_of(missing);
  std::string folded = text;
  folded.replace(folded.find("[0.0, 1.2, -2.6]"), 16, "[0.0, 1.2, -3.5]");
  EXPECT_NE(error_of(folded).find("lie_down_joints"), std::string::npos);
  std::string frozen = text;
  frozen.replace(frozen.find("frozen_state_ticks: 25"), 22, "frozen_state_ticks: 2.5");
  EXPECT_NE(error_of(frozen).find("whole number"), std::string::npos);
}

TEST(Supervisor, WaitsInDampingThenTakesTheCommandWithASoftStart) {
  Loop l;
  l.send_commands = false;
  deploy::SupervisorInput none;
  none.now_us = kTick;
  none.state = &l.state;
  none.state_received_us = kTick;
  const deploy::SupervisorOutput waiting = deploy::supervisor_step(l.p, l.s, none);
  EXPECT_EQ(waiting.mode, SupervisorMode::Waiting);
  EXPECT_EQ(waiting.command.kp[1], 0.0);
  EXPECT_EQ(waiting.command.kd[1], 4.0);
  l.send_commands = true;
  deploy::SupervisorOutput out = l.step();
  EXPECT_EQ(out.mode, SupervisorMode::Active);
  EXPECT_EQ(out.command.kp[1], 0.0);  // the ramp starts at 0
  l.run(static_cast<int>(l.p.soft_start_s / 2 / 0.002) - 1);
  out = l.step();
  EXPECT_NEAR(out.command.kp[1], 30.0, 0.2);   // half way: half the gain
  EXPECT_NEAR(out.command.tau_ff[1], 0.5, 0.01);
  EXPECT_NEAR(out.command.kd[1], 3.0, 0.02);   // from Damping's 4 to the command's 2
  l.run(static_cast<int>(l.p.soft_start_s / 0.002));
  out = l.step();
  EXPECT_DOUBLE_EQ(out.command.kp[1], 60.0);
  EXPECT_DOUBLE_EQ(out.command.kd[1], 2.0);
  EXPECT_EQ(static_cast<int>(out.command.mode), static_cast<int>(aliengo_command_t::MODE_STAND));
  ASSERT_EQ(out.command.n_inputs, 2);
  EXPECT_EQ(out.command.inputs[1].channel, "ALIENGO_COMMAND");
  EXPECT_EQ(out.command.inputs[1].seq, l.command.seq);
  EXPECT_EQ(out.clamped, 0);
  EXPECT_EQ(l.fault_text(), "");
}

TEST(Supervisor, ClampsTargetsGainsAndTorque) {
  Loop l;
  l.run(400);  // past the soft start
  const RobotParams r = robot();
  l.command.q_des[2] = 0.5;           // the calf beyond its upper limit (-0.65)
  l.command.dq_des[0] = 100.0;        // beyond 20 rad/s
  l.command.kp[4] = 1e4;              // beyond max_kp
  l.command.kd[5] = 1e3;              // beyond max_kd
  l.command.tau_ff[7] = -500.0;       // beyond the motor
  l.command.q_des[10] = l.state.q[10] + 1.0;  // 60 N m/rad x 1 rad: more torque than the thigh has
  const deploy::SupervisorOutput out = l.step();
  const aliengo_command_t& c = out.command;
  EXPECT_DOUBLE_EQ(c.q_des[2], r.joint_upper[2] - 0.05);
  EXPECT_DOUBLE_EQ(c.dq_des[0], r.velocity_limit[0]);
  EXPECT_DOUBLE_EQ(c.kp[4], 300.0);
  EXPECT_DOUBLE_EQ(c.kd[5], 20.0);
  EXPECT_NEAR(c.tau_ff[7], -r.torque_limit[1], 1e-12);
  const double tau10 = c.kp[10] * (c.q_des[10] - l.state.q[10]) + c.tau_ff[10];
  EXPECT_LE(std::abs(tau10), r.torque_limit[1] + 1e-9);
  EXPECT_GE(out.clamped, 6);
  EXPECT_EQ(out.mode, SupervisorMode::Active);  // clamps are not faults
}

// Each fault: Damping at the tick it is seen, the reason in a "fault" event.
struct FaultCase {
  const char* kind;
  void (*inject)(Loop&);
  int ticks_to_damping;  // the most ticks after the injection
};

class SupervisorFault : public ::testing::TestWithParam<FaultCase> {};

TEST_P(SupervisorFault, GoesToDampingWithItsReason) {
  const FaultCase& f = GetParam();
  Loop l;
  l.run(300);
  ASSERT_EQ(l.s.mode, SupervisorMode::Active);
  f.inject(l);
  int ticks = 0;
  deploy::SupervisorOutput out;
  do {
    out = l.step();
    EXPECT_TRUE(finite_command(out.command));
    ++ticks;
  } while (out.mode == SupervisorMode::Active && ticks < 200);
  EXPECT_EQ(out.mode, SupervisorMode::Damping);
  EXPECT_LE(ticks, f.ticks_to_damping);
  EXPECT_EQ(l.fault_text().rfind(std::string(f.kind) + ":", 0), 0u) << l.fault_text();
  EXPECT_EQ(l.s.fault, f.kind);
  for (int j = 0; j < 12; ++j) {
    EXPECT_EQ(out.command.kp[j], 0.0);
    EXPECT_EQ(out.command.tau_ff[j], 0.0);
    EXPECT_EQ(out.command.kd[j], 4.0);
  }
}

// 20 ms at 2 ms a tick: the 11th tick without one is beyond the limit.
INSTANTIATE_TEST_SUITE_P(
    EachFault, SupervisorFault,
    ::testing::Values(FaultCase{"stale_command", [](Loop& l) { l.send_commands = false; }, 11},
                      FaultCase{"non_finite_command",
                                [](Loop& l) { l.command.tau_ff[3] = std::numeric_limits<double>::quiet_NaN(); }, 1},
                      FaultCase{"non_finite_command",
                                [](Loop& l) { l.command.kp[11] = std::numeric_limits<double>::infinity(); }, 1},
                      FaultCase{"stale_state", [](Loop& l) { l.send_states = false; }, 11},
                      FaultCase{"frozen_state", [](Loop& l) { l.freeze = true; }, 26},
                      FaultCase{"bad_state", [](Loop& l) { l.state.q[5] = std::numeric_limits<double>::quiet_NaN(); }, 1},
                      FaultCase{"bad_state", [](Loop& l) { l.state.imu_orientation[0] = 0.9; }, 1},
                      FaultCase{"tilt",
                                [](Loop& l) {  // 0.6 rad about x
                                  l.state.imu_orientation[0] = std::cos(0.3);
                                  l.state.imu_orientation[1] = std::sin(0.3);
                                },
                                1},
                      FaultCase{"estop", [](Loop& l) { l.estop = true; }, 1},
                      // Four feet down and a sideways specific force of g: the ZMP a base height
                      // beyond the feet. 0.2 s at 2 ms a tick: the 101st tick outside faults.
                      FaultCase{"zmp_margin", [](Loop& l) { tip_sideways(l.state); }, 101},
                      // Fresh packets answering a state more than 50 ms behind: 26 ticks.
                      FaultCase{"stale_command", [](Loop& l) { l.old_answers = true; }, 26},
                      FaultCase{"loop_stall", [](Loop& l) { l.skip_ticks = 30; }, 1}),
    [](const ::testing::TestParamInfo<FaultCase>& p) { return std::string(p.param.kind) + std::to_string(p.index); });

// The ZMP limit's margin: inside on four feet standing still, outside by about the base height
// under a sideways g, and none with two feet down or in free fall.
TEST(SupervisorZmp, TheMarginFromTheImuAndTheFeetInContact) {
  const RobotParams r = robot();
  aliengo_state_t s = standing(1);
  EXPECT_FALSE(deploy::imu_zmp_margin(r, s).has_value());  // no foot in contact
  for (auto& c : s.foot_contact) c = 1;
  const std::optional<double> still = deploy::imu_zmp_margin(r, s);
  ASSERT_TRUE(still.has_value());
  EXPECT_GT(*still, 0.1);  // the base origin over the middle of the four feet
  tip_sideways(s);
  const std::optional<double> tipping = deploy::imu_zmp_margin(r, s);
  ASSERT_TRUE(tipping.has_value());
  EXPECT_LT(*tipping, -0.1);
  s.foot_contact[0] = s.foot_contact[1] = false;
  EXPECT_FALSE(deploy::imu_zmp_margin(r, s).has_value());
  s = standing(1);
  for (auto& c : s.foot_contact) c = 1;
  s.imu_accel[2] = 1.0;  // falling
  EXPECT_FALSE(deploy::imu_zmp_margin(r, s).has_value());
}

// A ZMP outside for less than the limit's time is no fault: a touchdown's spike passes.
TEST(SupervisorZmp, ABriefExcursionIsNoFault) {
  Loop l;
  l.run(300);
  ASSERT_EQ(l.s.mode, SupervisorMode::Active);
  const aliengo_state_t before = l.state;
  tip_sideways(l.state);
  l.run(90);  // 0.18 s
  l.state = before;
  l.run(200);
  EXPECT_EQ(l.s.mode, SupervisorMode::Active) << l.fault_text();
}

TEST(Supervisor, NoCommandAtAllIsAFaultAfterTheStartupTimeout) {
  Loop l;
  l.send_commands = false;
  deploy::SupervisorState& s = l.s;
  deploy::SupervisorOutput out;
  int ticks = 0;
  for (; ticks < 5000 && s.mode == SupervisorMode::Waiting; ++ticks) {
    ++l.tick;
    l.state = standing(l.tick);
    deploy::SupervisorInput in;
    in.now_us = l.tick * kTick;
    in.state = &l.state;
    in.state_received_us = in.now_us;
    out = deploy::supervisor_step(l.p, s, in);
  }
  EXPECT_EQ(s.mode, SupervisorMode::Damping);
  EXPECT_EQ(s.fault, "no_command");
  EXPECT_NEAR(ticks * 0.002, l.p.startup_timeout_s, 0.005);
}

TEST(Supervisor, AFaultIsLatchedThenLiesDownSlowlyToTheFoldedPose) {
  Loop l;
  l.run(300);
  l.estop = true;
  l.step();
  l.estop = false;  // the operator lets go, the controller goes on: the supervisor stays down
  const int damping_ticks = static_cast<int>(l.p.damping_s / 0.002);
  l.run(damping_ticks - 2);
  EXPECT_EQ(l.s.mode, SupervisorMode::Damping);
  deploy::SupervisorOutput out = l.step();
  out = l.step();
  ASSERT_EQ(out.mode, SupervisorMode::LyingDown);
  EXPECT_NEAR(out.command.q_des[1], 0.9, 1e-3);  // starts where the joints are
  EXPECT_EQ(static_cast<int>(out.command.mode), static_cast<int>(aliengo_command_t::MODE_STOP));
  double max_step = 0.0, last = out.command.q_des[2];
  while (out.mode == SupervisorMode::LyingDown) {
    out = l.step();
    max_step = std::max(max_step, std::abs(out.command.q_des[2] - last));
    last = out.command.q_des[2];
  }
  EXPECT_EQ(out.mode, SupervisorMode::Down);
  // Slow: the calf's 0.8 rad over 1.5 s, at most 1.5x the mean rate a tick (smoothstep).
  EXPECT_LT(max_step, 1.5 * 0.8 / (l.p.lie_down_s / 0.002) + 1e-9);
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_DOUBLE_EQ(out.command.q_des[3 * leg + 1], 1.2);
    EXPECT_DOUBLE_EQ(out.command.q_des[3 * leg + 2], -2.6);
  }
  l.run(100);
  EXPECT_EQ(l.s.mode, SupervisorMode::Down);
  int faults = 0;
  for (const auto& e : l.events) faults += e.kind == "fault" ? 1 : 0;
  EXPECT_EQ(faults, 1);
}

TEST(Supervisor, SameInputsSameBits) {
  Loop a, b;
  for (int i = 0; i < 600; ++i) {
    if (i == 400) a.send_commands = b.send_commands = false;
    const auto oa = a.step(), ob = b.step();
    ASSERT_EQ(std::memcmp(oa.command.tau_ff, ob.command.tau_ff, sizeof oa.command.tau_ff), 0);
    ASSERT_EQ(std::memcmp(oa.command.kp, ob.command.kp, sizeof oa.command.kp), 0);
  }
}

}  // namespace
}  // namespace zimp::test
