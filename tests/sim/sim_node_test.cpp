// The zimp-sim node's step machine in-process: what it publishes, and what it refuses to apply.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

#include "zimp/sim/sim_node.hpp"
#include "zimp/sim/standing_pd.hpp"

namespace zimp::sim {
namespace {

const std::string kScenario = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs/scenarios/impulse_2kg_cd.yaml";

aliengo_command_t standing_command(const SimNode& node, const SimNodeState& s) {
  const JointCommand j = standing_pd_command(node.plant);
  aliengo_command_t c{};
  c.utime = sim_utime(node, s);
  c.seq = s.commands_accepted + s.commands_rejected;
  c.mode = int8_t{aliengo_command_t::MODE_STAND};
  for (std::size_t i = 0; i < kNumLegJoints; ++i) {
    c.q_des[i] = j.q_des[i];
    c.dq_des[i] = j.dq_des[i];
    c.kp[i] = j.kp[i];
    c.kd[i] = j.kd[i];
    c.tau_ff[i] = j.tau_ff[i];
  }
  c.n_inputs = 0;
  return c;
}

TEST(SimNode, PublishesSimTimeAndNamesTheAppliedCommand) {
  const SimNode node(load_scenario(kScenario));
  SimNodeState s = make_node_state(node);
  SimOutputs out = sim_node_observe(node, s);
  EXPECT_EQ(out.terrain.size(), 1u);
  EXPECT_GT(out.terrain[0].n_bytes, 1000);
  EXPECT_EQ(out.state.utime, 0);
  EXPECT_EQ(out.state.n_inputs, 0);  // nothing applied yet
  EXPECT_EQ(out.state.base_source, int8_t{aliengo_state_t::BASE_FROM_SIMULATOR});
  std::vector<event_t> events;
  const aliengo_command_t c = standing_command(node, s);
  ASSERT_TRUE(sim_node_accept_command(node, s, c, events));
  EXPECT_TRUE(events.empty());
  sim_node_advance(node, s);
  out = sim_node_observe(node, s);
  EXPECT_TRUE(out.terrain.empty());
  EXPECT_EQ(out.state.utime, 2000);
  EXPECT_EQ(out.state.seq, 1);
  ASSERT_EQ(out.state.n_inputs, 1);
  EXPECT_EQ(out.state.inputs[0].channel, channel::kAliengoCommand);
  EXPECT_EQ(out.state.inputs[0].seq, c.seq);
  EXPECT_EQ(out.truth.utime, out.state.utime);
  EXPECT_NEAR(out.truth.total_mass, node.plant.total_mass(), 1e-12);
}

TEST(SimNode, BadCommandsAreRejectedCountedAndNeverApplied) {
  const SimNode node(load_scenario(kScenario));
  SimNodeState s = make_node_state(node);
  std::vector<event_t> events;
  ASSERT_TRUE(sim_node_accept_command(node, s, standing_command(node, s), events));
  const JointCommand good = s.applied;

  aliengo_command_t nan_cmd = standing_command(node, s);
  nan_cmd.tau_ff[4] = std::numeric_limits<double>::quiet_NaN();
  aliengo_command_t kp_cmd = standing_command(node, s);
  kp_cmd.kp[0] = -5.0;
  aliengo_command_t q_cmd = standing_command(node, s);
  q_cmd.q_des[2] = 0.5;  // calf range is -2.775 .. -0.646
  aliengo_command_t tau_cmd = standing_command(node, s);
  tau_cmd.tau_ff[1] = 500.0;  // a limit of 35 N m: far beyond what the motor can give
  for (const aliengo_command_t& bad : {nan_cmd, kp_cmd, q_cmd, tau_cmd}) {
    EXPECT_FALSE(sim_node_accept_command(node, s, bad, events));
  }
  EXPECT_EQ(s.commands_rejected, 4);
  EXPECT_EQ(s.commands_accepted, 1);
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[0].kind, "command_rejected");
  EXPECT_NE(events[0].text.find("non-finite"), std::string::npos);
  EXPECT_NE(events[1].text.find("kp[0]"), std::string::npos);
  EXPECT_NE(events[2].text.find("q_des[2]"), std::string::npos);
  EXPECT_NE(events[3].text.find("tau_ff[1]"), std::string::npos);
  EXPECT_DOUBLE_EQ(events[3].value, 4.0);
  EXPECT_EQ(s.applied.tau_ff, good.tau_ff);  // the good command stays in force
  EXPECT_EQ(s.applied.kp, good.kp);
  // A feed-forward somewhat above the limit is applied, and the motor saturates (as on the robot).
  aliengo_command_t saturating = standing_command(node, s);
  saturating.tau_ff[2] = 50.0;  // calf limit 44.4
  EXPECT_TRUE(sim_node_accept_command(node, s, saturating, events));
  EXPECT_DOUBLE_EQ(low_level_torque(node.plant, s.applied, s.applied.q_des, LegVector{})[2], 44.4);
  // Damping commands (kp = 0) may leave q_des anywhere.
  aliengo_command_t damping = standing_command(node, s);
  for (std::size_t i = 0; i < kNumLegJoints; ++i) damping.kp[i] = damping.q_des[i] = damping.tau_ff[i] = 0.0;
  EXPECT_TRUE(sim_node_accept_command(node, s, damping, events));
}

TEST(SimNode, DisturbanceEdgesBecomeEventsAtTheirTicks) {
  const SimNode node(load_scenario(kScenario));  // 8 pulses from 2 s, every 2 s, 0.2 s long
  SimNodeState s = make_node_state(node);
  std::vector<event_t> all, unused;
  sim_node_accept_command(node, s, standing_command(node, s), unused);
  while (sim_utime(node, s) < 4'300'000) {
    SimOutputs out = sim_node_observe(node, s);
    for (event_t& e : out.events) all.push_back(e);
    sim_node_advance(node, s);
  }
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].kind, "disturbance_start");
  EXPECT_EQ(all[0].utime, 2'000'000);
  EXPECT_EQ(all[1].kind, "disturbance_end");
  EXPECT_EQ(all[1].utime, 2'200'000);
  EXPECT_EQ(all[2].utime, 4'000'000);
  EXPECT_DOUBLE_EQ(all[0].value, 30.0);
  EXPECT_EQ(all[3].seq, 3);
  EXPECT_FALSE(s.fell);
}

// The scenario's end-effector reference: nothing before its start, then a ZIMP_TELEOP every tick
// anchored at the true end-effector of the start tick, with the rate of the path.
TEST(SimNode, SendsTheEndEffectorReferenceEveryTickFromItsStartAnchoredWhereItWas) {
  const SimNode node(load_scenario(std::string(ZIMP_SOURCE_DIR) + "/datasets/configs/scenarios/lab_ee_sine.yaml"));
  ASSERT_TRUE(node.scenario.ee_reference);
  SimNodeState s = make_node_state(node);
  std::vector<event_t> events;
  std::optional<Vec3> anchor;
  int seen = 0;
  for (int k = 0; k <= static_cast<int>(3.1 / 0.002); ++k) {
    const SimOutputs out = sim_node_observe(node, s);
    const double t = static_cast<double>(out.state.utime) * 1e-6;
    if (t < 3.0 - 1e-9) {
      EXPECT_TRUE(out.teleop.empty()) << t;
    } else {
      ASSERT_EQ(out.teleop.size(), 1u) << t;
      const teleop_t& tp = out.teleop[0];
      EXPECT_TRUE(tp.ee_reference_active);
      EXPECT_EQ(tp.command, int8_t{teleop_t::COMMAND_NONE});
      const Vec3 r(tp.ee_reference[0], tp.ee_reference[1], tp.ee_reference[2]);
      if (!anchor) {
        anchor = Vec3(out.truth.ee_position[0], out.truth.ee_position[1], out.truth.ee_position[2]);
        EXPECT_LT((r - *anchor).norm(), 1e-12);
      }
      const EeReferencePoint expected = ee_reference_at(*node.scenario.ee_reference, t);
      EXPECT_LT((r - (*anchor + expected.offset)).norm(), 1e-12);
      EXPECT_NEAR(tp.ee_reference_velocity[1], expected.velocity.y(), 1e-12);
      ++seen;
    }
    ASSERT_TRUE(sim_node_accept_command(node, s, standing_command(node, s), events));
    sim_node_advance(node, s);
  }
  EXPECT_EQ(seen, 51);
}

}  // namespace
}  // namespace zimp::sim
