#include "replay_mode.hpp"

#include "replay_io.hpp"
#include "zimp/channels.hpp"
#include "zimp/controller/node.hpp"

namespace zimp::controller {
namespace {

// Fields that measure the machine, not the controller: a replay takes them from the log (as
// data) and `zimp replay` leaves them out of the comparison unless asked. The one list.
const std::vector<std::string> kMachineMeasurements = {"ZIMP_PLAN.solve_time_s"};

}  // namespace

std::string describe_io() {
  namespace ch = channel;
  using node_replay::channel_json;
  return node_replay::describe_io(
      {"zimp-controller", "zimp-controller", ch::kAliengoState, ch::kAliengoCommand,
       {channel_json<aliengo_state_t>(ch::kAliengoState), channel_json<arm_state_t>(ch::kArmState),
        channel_json<wrench_t>(ch::kWrench), channel_json<teleop_t>(ch::kTeleop), channel_json<terrain_t>(ch::kTerrain)},
       {channel_json<event_t>(ch::kEvent), channel_json<gait_t>(ch::kGait), channel_json<plan_t>(ch::kPlan),
        channel_json<aliengo_command_t>(ch::kAliengoCommand)},
       kMachineMeasurements,
       {{"controller", "--config"}, {"robot", "--robot"}, {"gait", "--gait"}, {"payload", "--payload"}, {"regime", "--regime"}}});
}

void replay_feed(ControllerParams params, const std::string& feed_path, const std::string& out_path) {
  node_replay::ReplayFiles files(feed_path, out_path);
  ControllerNode node(std::move(params), SolveClock::Wall, SolveExecution::Inline);  // the solve time is the log's
  std::optional<double> recorded_solve_time_s;  // of the recorded plan of the coming tick
  namespace ch = channel;
  const std::string recorded_plan = std::string(node_replay::kRecordedPrefix) + ch::kPlan;
  // One input message handed to the node, or refused with the event the live shell publishes.
  auto feed = [&](const lcm::LogEvent& ev, auto on_message, auto tag) {
    typename decltype(tag)::type m;
    if (node_replay::decode(ev, m)) {
      on_message(m);
    } else {
      files.write(ch::kEvent, node.refused(ev.channel, static_cast<std::size_t>(ev.datalen)));
    }
  };
  while (const lcm::LogEvent* ev = files.next()) {
    const std::string& c = ev->channel;
    if (c == recorded_plan) {
      plan_t p;
      if (node_replay::decode(*ev, p)) recorded_solve_time_s = p.solve_time_s;
    } else if (c == ch::kAliengoState) {
      feed(*ev, [&](const aliengo_state_t& s) {
        const NodeOutputs o = node.on_state(s, recorded_solve_time_s);
        recorded_solve_time_s.reset();
        for (const auto& e : o.events) files.write(ch::kEvent, e);
        if (o.gait) files.write(ch::kGait, *o.gait);
        if (o.plan) files.write(ch::kPlan, *o.plan);
        files.write(ch::kAliengoCommand, o.command);
      }, std::type_identity<aliengo_state_t>{});
    } else if (c == ch::kArmState) {
      feed(*ev, [&](const arm_state_t& m) { node.on_arm(m); }, std::type_identity<arm_state_t>{});
    } else if (c == ch::kWrench) {
      feed(*ev, [&](const wrench_t& m) { node.on_wrench(m); }, std::type_identity<wrench_t>{});
    } else if (c == ch::kTeleop) {
      feed(*ev, [&](const teleop_t& m) { node.on_teleop(m); }, std::type_identity<teleop_t>{});
    } else if (c == ch::kTerrain) {
      feed(*ev, [&](const terrain_t& m) { node.on_terrain(m); }, std::type_identity<terrain_t>{});
    }
  }
}

}  // namespace zimp::controller
