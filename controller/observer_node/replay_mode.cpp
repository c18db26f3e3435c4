#include "replay_mode.hpp"

#include "replay_io.hpp"
#include "zimp/channels.hpp"

namespace zimp::controller {

std::string describe_observer_io() {
  namespace ch = channel;
  using node_replay::channel_json;
  return node_replay::describe_io(
      {kObserverNodeName, kObserverNodeName, ch::kAliengoState, ch::kWrench,
       {channel_json<aliengo_state_t>(ch::kAliengoState), channel_json<arm_state_t>(ch::kArmState)},
       {channel_json<event_t>(ch::kEvent), channel_json<wrench_t>(ch::kWrench)},
       {},  // no field measures the machine: the step has no clock
       {{"observer", "--config"}, {"arm", "--arm"}, {"payload", "--payload"}, {"regime", "--regime"}}});
}

void replay_observer_feed(ObserverParams params, const std::string& feed_path, const std::string& out_path) {
  node_replay::ReplayFiles files(feed_path, out_path);
  ObserverNode node(std::move(params));
  namespace ch = channel;
  while (const lcm::LogEvent* ev = files.next()) {
    const std::string& c = ev->channel;
    if (c == ch::kAliengoState) {
      aliengo_state_t s;
      if (!node_replay::decode(*ev, s)) {
        files.write(ch::kEvent, node.refused(c, static_cast<std::size_t>(ev->datalen)));
        continue;
      }
      const ObserverOutputs o = node.on_state(s);
      for (const auto& e : o.events) files.write(ch::kEvent, e);
      if (o.wrench) files.write(ch::kWrench, *o.wrench);
    } else if (c == ch::kArmState) {
      arm_state_t a;
      if (node_replay::decode(*ev, a)) {
        node.on_arm(a);
      } else {
        files.write(ch::kEvent, node.refused(c, static_cast<std::size_t>(ev->datalen)));
      }
    }
  }
}

}  // namespace zimp::controller
