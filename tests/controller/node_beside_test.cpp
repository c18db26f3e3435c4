// The MPC beside the ticks (mpc.apply_after_ticks d > 0, controller/README.md "LCM behaviour"):
// ControllerNode solves on its own thread and applies each plan exactly d ticks after the state it
// was asked for, so two runs give the same bits; an e-stop and a new start while a solve is in
// flight, and the node's end with one in flight, neither crash nor hang.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "controller_fixtures.hpp"
#include "zimp/channels.hpp"
#include "zimp/controller/node.hpp"
#include "zimp/sim/scenario.hpp"
#include "zimp/sim/sim_node.hpp"

namespace zimp::test {
namespace {

constexpr int kAfter = 3;

struct BesideRun {
  std::vector<std::vector<std::uint8_t>> commands;  // every ALIENGO_COMMAND, encoded
  std::map<std::int64_t, std::int64_t> plan_state;  // plan seq -> the state seq it was asked for
  std::map<std::int64_t, std::int64_t> first_use;   // plan seq -> the state seq of the first command naming it
  bool fell = false;
  int modes_damping = 0;
};

// `teleops`: at a state seq, the ZIMP_TELEOP the operator sends then (START, ESTOP...).
BesideRun walk(const std::map<std::int64_t, std::int8_t>& teleops, double duration_s, int after = kAfter) {
  const std::string dir = ::testing::TempDir() + "node_beside";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/s.yaml";
  std::ofstream(path) << "scenario:\n  name: beside\n  robot: " << stock_config("aliengo.yaml") << "\n  arm: "
                      << stock_config("arm.yaml") << "\n  controller: " << stock_config("controller.yaml")
                      << "\n  payload: 2.0\n  regime: cd\n  forward_speed: 0.1\n  walk_start: 0.5\n  duration: " << duration_s
                      << "\n  timing: lockstep\n  noise: {seed: 1}\n";
  const sim::Scenario scenario = sim::load_scenario(path);
  const sim::SimNode node(scenario);
  sim::SimNodeState st = sim::make_node_state(node);
  controller::ControllerParams params = stock_controller("gait_back_diagonal_crawl_df08.yaml");
  params.mpc.apply_after_ticks = after;
  // On the node's own thread, timed by that thread's CPU clock: a solve the machine delays past
  // the deadline would hold the plan in one run and not the other (the wall clock is live's).
  controller::ControllerNode ctl(params, controller::SolveClock::ThreadCpu);
  BesideRun r;
  std::int64_t teleop_seq = 1000;
  for (;;) {
    const sim::SimOutputs out = sim::sim_node_observe(node, st);
    for (const terrain_t& t : out.terrain) ctl.on_terrain(t);
    for (const teleop_t& t : out.teleop) ctl.on_teleop(t);
    ctl.on_arm(out.arm);
    if (const auto it = teleops.find(out.state.seq); it != teleops.end()) {
      teleop_t t{};
      t.utime = out.state.utime;
      t.seq = teleop_seq++;
      t.command = it->second;
      t.base_velocity[0] = 0.1;
      ctl.on_teleop(t);
    }
    const controller::NodeOutputs o = ctl.on_state(out.state);
    if (o.plan) r.plan_state[o.plan->seq] = o.plan->inputs.at(0).seq;
    for (const input_ref_t& ref : o.command.inputs) {
      if (ref.channel == channel::kPlan && !r.first_use.count(ref.seq)) r.first_use[ref.seq] = out.state.seq;
    }
    if (o.command.mode == aliengo_command_t::MODE_DAMPING) ++r.modes_damping;
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(o.command.getEncodedSize()));
    o.command.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    r.commands.push_back(std::move(bytes));
    std::vector<event_t> events;
    sim::sim_node_accept_command(node, st, o.command, events);
    if (sim::sim_node_done(node, st)) break;
    sim::sim_node_advance(node, st);
  }
  r.fell = st.fell;
  return r;
}

TEST(ControllerNodeBeside, EachPlanIsFirstUsedDTicksAfterItsStateAndTwoRunsAgreeBitForBit) {
  const BesideRun a = walk({}, 3.0);
  const BesideRun b = walk({}, 3.0);
  EXPECT_FALSE(a.fell);
  ASSERT_GT(a.plan_state.size(), 100u);
  for (const auto& [plan, state] : a.plan_state) {
    ASSERT_TRUE(a.first_use.count(plan)) << "plan " << plan << " never used";
    EXPECT_EQ(a.first_use.at(plan), state + kAfter) << "plan " << plan;
  }
  ASSERT_EQ(a.commands.size(), b.commands.size());
  for (std::size_t i = 0; i < a.commands.size(); ++i) ASSERT_EQ(a.commands[i], b.commands[i]) << "command " << i;
}

TEST(ControllerNodeBeside, AnEstopAndANewStartWithASolveInFlightNeitherCrashNorHang) {
  // A state that asked for a plan (from a first run: the same bits until the e-stop), then an
  // e-stop one state later, the damping cleared and a new start: with d = 5 the new start asks
  // for a plan while the old one is still in flight (the node waits for it and drops it).
  constexpr int kLong = 5;
  const BesideRun first = walk({}, 2.5, kLong);
  std::int64_t asked = -1;
  for (const auto& [plan, state] : first.plan_state) {
    if (state >= 900) {
      asked = state;
      break;
    }
  }
  ASSERT_GT(asked, 0);
  const BesideRun r = walk({{asked + 1, teleop_t::COMMAND_ESTOP}, {asked + 2, teleop_t::COMMAND_START},
                            {asked + 3, teleop_t::COMMAND_START}},
                           2.5, kLong);
  EXPECT_GE(r.modes_damping, 1);
  EXPECT_FALSE(r.fell);
  // Walking again: a plan asked for at the new start, applied kLong states later, and more after.
  EXPECT_TRUE(std::any_of(r.plan_state.begin(), r.plan_state.end(), [&](const auto& p) { return p.second == asked + 3; }));
  ASSERT_FALSE(r.plan_state.empty());
  EXPECT_GT(r.plan_state.rbegin()->second, asked + 100);
  for (const auto& [plan, state] : r.plan_state) {
    if (state > asked && r.first_use.count(plan)) {
      EXPECT_EQ(r.first_use.at(plan), state + kLong) << "plan " << plan;
    }
  }
}

}  // namespace
}  // namespace zimp::test
