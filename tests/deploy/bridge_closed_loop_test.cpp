// The bridge's tick (deploy/bridge.hpp: estimator and supervisor) between the MuJoCo plant and
// the controller, in one process and in lockstep: deterministic, so each fault's timing is exact
// to the tick. The controller walks on the estimated state; then one fault; the robot must end
// down without tipping over (the plant's true base tilt). The same faults through the binaries,
// in realtime, are bridge_fault_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>

#include "zimp/common/files.hpp"
#include "zimp/controller/node.hpp"
#include "zimp/controller/node_config.hpp"
#include "zimp/deploy/bridge.hpp"
#include "zimp/sim/scenario.hpp"
#include "zimp/sim/sim_node.hpp"
#include "walk_scenario.hpp"

namespace zimp::test {
namespace {

const std::string kConfigs = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs";

std::string scenario_file(double duration) {
  // A folder per test: ctest runs them at once.
  return write_walk_scenario(::testing::TempDir() + "bridge_closed_loop/" +
                                 ::testing::UnitTest::GetInstance()->current_test_info()->name(),
                             duration, "lockstep");
}

struct Injection {
  int64_t at_us = std::numeric_limits<int64_t>::max();
  bool controller_dead = false;     // no command from `at` on
  int64_t stall_us = 0;             // > 0: no command for this long from `at`
  bool nan_command = false;         // one NaN command at `at`
  bool estop = false;               // from `at` on
  bool frozen_state = false;        // the link repeats the state of `at` (new seq, utime) from then on
  int command_delay_ticks = 0;      // the controller's answer reaches the bridge this many ticks later
};

struct Outcome {
  std::vector<event_t> events;
  int64_t fault_utime = -1;
  std::string fault;
  std::vector<std::string> modes;
  double max_tilt_after = 0, final_height = 0, max_tilt_before = 0;
  bool fell = false;
  double travelled_before = 0;  // m along x at the injection
  bool walking_at_injection = false;  // the controller's last command was a walk's
  double final_tilt = 0;
};

Outcome run(double duration, const Injection& inj) {
  const sim::Scenario scenario = sim::load_scenario(scenario_file(duration));
  const sim::SimNode node(scenario);
  sim::SimNodeState st = sim::make_node_state(node);
  controller::ControllerNode ctl(controller::load_controller_params(kConfigs + "/controller.yaml", "", ""));
  const deploy::BridgeParams bp = deploy::load_bridge_config(kConfigs + "/bridge.yaml");
  deploy::BridgeState bs;
  std::deque<aliengo_command_t> in_flight;  // controller answers on their way to the bridge
  std::optional<aliengo_command_t> latest;
  int64_t latest_at = 0;
  aliengo_state_t robot, frozen;
  bool have_frozen = false;
  Outcome o;
  for (;;) {
    const sim::SimOutputs out = sim::sim_node_observe(node, st);
    const int64_t now = out.state.utime;
    for (const terrain_t& t : out.terrain) ctl.on_terrain(t);
    for (const teleop_t& t : out.teleop) ctl.on_teleop(t);
    for (const event_t& e : out.events) o.fell = o.fell || e.kind == "fall";
    ctl.on_arm(out.arm);
    const bool injected = now >= inj.at_us;
    const double tilt = tilt_of(out.state.base_orientation);
    if (injected) {
      o.max_tilt_after = std::max(o.max_tilt_after, tilt);
    } else {
      o.max_tilt_before = std::max(o.max_tilt_before, tilt);
      o.travelled_before = out.state.base_position[0];
      o.walking_at_injection = latest && latest->mode == aliengo_command_t::MODE_WALK;
    }
    o.final_height = out.state.base_position[2];
    o.final_tilt = tilt;
    robot = out.state;
    if (inj.frozen_state && injected) {
      if (!have_frozen) frozen = robot, have_frozen = true;
      const int64_t seq = robot.seq, utime = robot.utime;
      robot = frozen;
      robot.seq = seq;
      robot.utime = utime;
    }
    // Commands that arrive this tick (sent `command_delay_ticks` ticks ago).
    while (!in_flight.empty() && in_flight.front().utime <= now - inj.command_delay_ticks * node.tick_us) {
      latest = in_flight.front();
      latest_at = now;
      in_flight.pop_front();
    }
    deploy::BridgeInput in;
    in.now_us = now;
    in.robot = &robot;
    in.robot_received_us = now;
    in.command = latest ? &*latest : nullptr;
    in.command_received_us = latest_at;
    in.estop = inj.estop && injected;
    const deploy::BridgeOutput b = deploy::bridge_tick(bp, bs, in);
    for (const event_t& e : b.events) {
      o.events.push_back(e);
      if (e.kind == "supervisor_fault" && o.fault_utime < 0) {
        o.fault_utime = e.utime;
        o.fault = e.text.substr(0, e.text.find(':'));
      }
      if (e.kind == "supervisor_mode") o.modes.push_back(e.text.substr(e.text.rfind(' ') + 1));
    }
    std::vector<event_t> rejected;
    sim::sim_node_accept_command(node, st, b.command, rejected);
    EXPECT_TRUE(rejected.empty()) << "the plant refused the bridge's command at " << now << ": " << (rejected.empty() ? "" : rejected[0].text);
    // The controller answers the published (estimated) state.
    const bool silent = (inj.controller_dead && injected) || (injected && now < inj.at_us + inj.stall_us);
    for (const aliengo_state_t& published : b.states) {
      aliengo_command_t c = ctl.on_state(published).command;
      if (inj.nan_command && now == inj.at_us) c.tau_ff[4] = std::numeric_limits<double>::quiet_NaN();
      if (!silent) in_flight.push_back(c);
    }
    if (sim::sim_node_done(node, st)) break;
    sim::sim_node_advance(node, st);
  }
  return o;
}

constexpr int64_t kInjectAt = 2'500'000;  // 1.5 s into the walk
constexpr double kDuration = 5.0;         // the fault, 0.3 s damping, 1.5 s lying down, 0.7 s down

void expect_down(const Outcome& o, const std::string& fault, double within_s, double max_tilt_after = 0.6) {
  EXPECT_EQ(o.fault, fault);
  const double latency = static_cast<double>(o.fault_utime - kInjectAt) * 1e-6;
  EXPECT_GE(latency, 0.0);
  EXPECT_LE(latency, within_s + 1e-9);
  EXPECT_EQ(o.modes, (std::vector<std::string>{"active", "damping", "lying_down", "down"}));
  EXPECT_FALSE(o.fell);
  EXPECT_TRUE(o.walking_at_injection);
  EXPECT_LT(o.max_tilt_before, 0.2);
  // The damped sink with a leg in swing tilts the trunk (measured 0.43 rad); the fall limit is
  // 40 degrees (0.70 rad). It ends flat on the ground.
  EXPECT_LT(o.max_tilt_after, max_tilt_after);
  EXPECT_LT(o.final_tilt, 0.05);
  EXPECT_LT(o.final_height, 0.15);
  std::printf("[ bridge   ] %s: damping %.0f ms after the injection; true tilt max %.3f rad before, %.3f after, %.3f at the end; base down at %.3f m\n",
              fault.c_str(), latency * 1e3, o.max_tilt_before, o.max_tilt_after, o.final_tilt, o.final_height);
}

TEST(BridgeClosedLoop, WalksOnTheEstimateWithoutAFault) {
  const Outcome o = run(4.0, Injection{});
  EXPECT_EQ(o.fault, "");
  EXPECT_EQ(o.modes, std::vector<std::string>{"active"});
  EXPECT_FALSE(o.fell);
  EXPECT_GT(o.travelled_before, 0.1);  // the controller on the true state: 0.131 m
  std::printf("[ bridge   ] walked %.3f m in 3 s on the estimate, max tilt %.3f rad\n", o.travelled_before, o.max_tilt_before);
}

// The live path's latency (state to the bus, the controller, the command back, to the robot):
// two ticks late, the walk and the stale-command limit still hold.
TEST(BridgeClosedLoop, WalksWithTheCommandTwoTicksLate) {
  Injection late;
  late.command_delay_ticks = 2;
  const Outcome o = run(4.0, late);
  EXPECT_EQ(o.fault, "");
  EXPECT_FALSE(o.fell);
  EXPECT_GT(o.travelled_before, 0.1);
  std::printf("[ bridge   ] two ticks late: walked %.3f m in 3 s, max tilt %.3f rad\n", o.travelled_before, o.max_tilt_before);
}

TEST(BridgeClosedLoop, ControllerKilled) {
  Injection i;
  i.at_us = kInjectAt;
  i.controller_dead = true;
  expect_down(run(kDuration, i), "stale_command", 0.022);
}

TEST(BridgeClosedLoop, Stall50ms) {
  Injection i;
  i.at_us = kInjectAt;
  i.stall_us = 50'000;
  expect_down(run(kDuration, i), "stale_command", 0.022);
}

TEST(BridgeClosedLoop, NanCommand) {
  Injection i;
  i.at_us = kInjectAt;
  i.nan_command = true;
  expect_down(run(kDuration, i), "non_finite_command", 0.002);
}

TEST(BridgeClosedLoop, Estop) {
  Injection i;
  i.at_us = kInjectAt;
  i.estop = true;
  expect_down(run(kDuration, i), "estop", 0.0);
}

TEST(BridgeClosedLoop, FrozenState) {
  Injection i;
  i.at_us = kInjectAt;
  i.frozen_state = true;
  // The fold starts from the frozen joints, not from where the legs have sunk to, so the move
  // yanks them first (measured 0.65 rad): below the fall limit, no more.
  expect_down(run(kDuration, i), "frozen_state", 0.052, 0.70);
}

}  // namespace
}  // namespace zimp::test
