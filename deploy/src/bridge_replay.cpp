#include "zimp/deploy/bridge_replay.hpp"

#include <map>
#include <utility>

#include "zimp/channels.hpp"
#include "zimp/common/error.hpp"
#include "zimp/recorder/log_reader.hpp"
#include "zimp/safe_decode.hpp"

namespace zimp::deploy {
namespace {

template <typename T>
replay::Output output_of(const char* channel, const T& m) {
  replay::Output o;
  o.channel = channel;
  o.bytes.resize(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(o.bytes.data(), 0, static_cast<int>(o.bytes.size()));
  o.utime = m.utime;
  o.seq = m.seq;
  return o;
}

// The supervisor's events (what bridge_tick publishes), not the loop's own (loop_timing,
// bridge_end: the machine's timing).
bool from_the_tick(const event_t& e) { return e.source == kBridgeName && (e.kind == "supervisor_fault" || e.kind == "supervisor_mode"); }

struct RecordedBridge {
  std::map<int64_t, aliengo_state_t> robot;                       // ZIMP_ROBOT_STATE by seq
  std::map<std::pair<int64_t, int64_t>, aliengo_command_t> commands;  // ALIENGO_COMMAND by (seq, utime)
  std::vector<bridge_tick_t> ticks;
  std::vector<replay::Output> outputs;  // what the bridge published and sent, in order
};

RecordedBridge read_log(const std::string& log) {
  RecordedBridge r;
  recorder::LogReader reader(log);
  while (const recorder::LogEvent* ev = reader.next()) {
    const std::string ch(ev->channel);
    if (ch == channel::kRobotState) {
      aliengo_state_t m;
      if (safe_decode(ev->data, ev->size, m)) r.robot[m.seq] = m;
    } else if (ch == channel::kAliengoCommand) {
      aliengo_command_t m;
      if (safe_decode(ev->data, ev->size, m)) r.commands[{m.seq, m.utime}] = m;
    } else if (ch == channel::kBridgeTick) {
      bridge_tick_t m;
      if (safe_decode(ev->data, ev->size, m)) {
        r.outputs.push_back(output_of(channel::kAliengoCommand, m.sent));
        r.ticks.push_back(std::move(m));
      }
    } else if (ch == channel::kAliengoState) {
      aliengo_state_t m;
      if (safe_decode(ev->data, ev->size, m) && m.base_source == aliengo_state_t::BASE_FROM_ESTIMATOR) {
        r.outputs.push_back(output_of(channel::kAliengoState, m));
      }
    } else if (ch == channel::kEvent) {
      event_t m;
      if (safe_decode(ev->data, ev->size, m) && from_the_tick(m)) r.outputs.push_back(output_of(channel::kEvent, m));
    }
  }
  if (r.ticks.empty()) {
    throw InputError(log + ": no " + std::string(channel::kBridgeTick) + " (a log recorded without zimp-bridge, or before it recorded its ticks)");
  }
  return r;
}

}  // namespace

BridgeReplayResult replay_bridge(const BridgeParams& params, const std::string& log) {
  const RecordedBridge rec = read_log(log);
  const auto missing = [&](const bridge_tick_t& t, const char* named_channel, int64_t seq) {
    return InputError(log + ": " + std::string(channel::kBridgeTick) + " seq " + std::to_string(t.seq) + " names " + named_channel +
                      " seq " + std::to_string(seq) + ", which the log does not hold");
  };
  auto robot_state = [&](int64_t seq, const bridge_tick_t& t) -> const aliengo_state_t& {
    const auto it = rec.robot.find(seq);
    if (it == rec.robot.end()) throw missing(t, channel::kRobotState, seq);
    return it->second;
  };
  BridgeState state;
  std::vector<replay::Output> replayed;
  std::vector<aliengo_state_t> arrived;
  for (const bridge_tick_t& t : rec.ticks) {
    BridgeInput in;
    in.now_us = t.utime;
    arrived.clear();
    for (const int64_t seq : t.arrived_seq) arrived.push_back(robot_state(seq, t));
    in.arrived = &arrived;
    in.robot = t.robot_seq >= 0 ? &robot_state(t.robot_seq, t) : nullptr;
    in.robot_received_us = t.robot_received_us;
    if (t.command_seq >= 0) {
      const auto it = rec.commands.find({t.command_seq, t.command_utime});
      if (it == rec.commands.end()) throw missing(t, channel::kAliengoCommand, t.command_seq);
      in.command = &it->second;
    }
    in.command_received_us = t.command_received_us;
    in.estop = t.estop;
    const BridgeOutput out = bridge_tick(params, state, in);
    for (const aliengo_state_t& m : out.states) replayed.push_back(output_of(channel::kAliengoState, m));
    for (const event_t& e : out.events) replayed.push_back(output_of(channel::kEvent, e));
    replayed.push_back(output_of(channel::kAliengoCommand, out.command));
    state.seq_event += t.loop_events;  // the loop's own events took their seqs
  }
  BridgeReplayResult r;
  r.ticks = static_cast<long>(rec.ticks.size());
  r.comparison = replay::compare_outputs(rec.outputs, replayed, {});
  return r;
}

}  // namespace zimp::deploy
