#pragma once
// The zimp-sim node as a deterministic step machine (the shell in apps/ only moves messages):
//   outputs = sim_node_observe(node, state)        messages for the current sim time
//   sim_node_accept_command(node, state, command)  validate, then apply from the next tick
//   sim_node_advance(node, state)                  one 500 Hz tick of the plant
// All memory is in SimNodeState; every message's utime is sim time; noise comes from the
// scenario's seed; a tick is the robot config's control period. In lockstep the shell calls advance only after the command answering the
// last ALIENGO_STATE arrived, so two runs give identical messages.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "zimp/channels.hpp"
#include "zimp/core/gaussian_noise.hpp"
#include "zimp/sim/plant.hpp"
#include "zimp/sim/scenario.hpp"

namespace zimp::sim {

inline constexpr const char* kNodeName = "zimp-sim";
inline constexpr double kFootContactThreshold = 10.0;  // N: the foot sensor's contact flag

// Immutable: the plant, what acts on it, and the scenario's teleop.
struct SimNode {
  explicit SimNode(const Scenario& scenario);
  Scenario scenario;
  Plant plant;
  std::vector<DisturbanceEdge> edges;
  std::int64_t tick_us;  // one tick of sim time: the robot's control period
};

struct SimNodeState {
  PlantState plant;
  JointCommand applied;                // the command in force (limp until the first good one)
  std::optional<input_ref_t> applied_ref;  // which ALIENGO_COMMAND that was
  std::int64_t tick = 0;
  std::int64_t seq_state = 0, seq_arm = 0, seq_truth = 0, seq_event = 0, seq_teleop = 0, seq_terrain = 0;
  std::size_t next_edge = 0;
  std::size_t next_command = 0;  // the scenario's next velocity command
  Vec3 commanded_velocity = Vec3::Zero();  // the last one sent (the end-effector stream repeats it)
  std::optional<Vec3> ee_anchor;           // world end-effector when its reference started
  bool terrain_sent = false;
  bool fell = false;
  std::int64_t commands_accepted = 0;
  std::int64_t commands_rejected = 0;
  GaussianNoise noise;  // the scenario's seed (core/gaussian_noise.hpp: the same stream on every machine)
};

SimNodeState make_node_state(const SimNode& node);

struct SimOutputs {
  std::vector<terrain_t> terrain;  // once, at the first observation
  std::vector<event_t> events;     // disturbance edges crossed, fall, rejected commands
  std::vector<teleop_t> teleop;    // the scenario's velocity commands, each at its start; every tick
                                   // from its start, the end-effector reference
  arm_state_t arm;
  sim_truth_t truth;
  aliengo_state_t state;  // publish last: in lockstep it is what the controller answers
};

std::int64_t sim_utime(const SimNode& node, const SimNodeState& s);  // microseconds of sim time
SimOutputs sim_node_observe(const SimNode& node, SimNodeState& state);

// Rejects (and counts, with a ZIMP_EVENT `command_rejected` in `events`) a command with a
// non-finite value, a gain outside [0, kMaxKp] / [0, kMaxKd], a position target outside the
// joint range or a velocity target above the limit where its gain is on, or a feed-forward beyond
// kMaxFeedForwardOverLimit x the motor's torque limit (a value no controller means). A rejected
// command is never applied: the previous one stays. Within that, the motor saturates as the
// robot's does: the total torque is clamped to the limit.
inline constexpr double kMaxKp = 1000.0;  // N m/rad
inline constexpr double kMaxKd = 100.0;   // N m s/rad
inline constexpr double kMaxFeedForwardOverLimit = 2.0;
bool sim_node_accept_command(const SimNode& node, SimNodeState& state, const aliengo_command_t& command,
                             std::vector<event_t>& events);

void sim_node_advance(const SimNode& node, SimNodeState& state);

bool sim_node_done(const SimNode& node, const SimNodeState& state);  // duration reached or fell

// The ZIMP_EVENT `sim_end` that closes a run: sim time, commands accepted and rejected (its
// value), and in realtime the ticks that ran without a fresh command, damaged packets refused.
event_t sim_end_event(const SimNode& node, SimNodeState& state, long late_ticks, long refused_packets);

}  // namespace zimp::sim
