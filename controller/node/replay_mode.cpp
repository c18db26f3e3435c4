#include "replay_mode.hpp"

#include <lcm/lcm-cpp.hpp>

#include <nlohmann/json.hpp>
#include <string_view>

#include "zimp/channels.hpp"
#include "zimp/common/build_id.hpp"
#include "zimp/common/error.hpp"
#include "zimp/controller/node.hpp"
#include "zimp/safe_decode.hpp"

namespace zimp::controller {
namespace {

// Fields that measure the machine, not the controller: a replay takes them from the log (as
// data) and `zimp replay` leaves them out of the comparison unless asked. The one list.
constexpr const char* kMachineMeasurements[] = {"ZIMP_PLAN.solve_time_s"};
// A recorded output the feed carries as data is on this prefix + its channel.
constexpr std::string_view kRecordedPrefix = "RECORDED/";

template <typename T>
nlohmann::json channel_json(const char* channel) {
  return {{"channel", channel}, {"type", T::getTypeName()}};
}

template <typename T>
void write_message(lcm::LogFile& out, const char* channel, const T& msg) {
  lcm::LogEvent ev;
  ev.eventnum = 0;
  ev.timestamp = msg.utime;
  ev.channel = channel;
  const int size = msg.getEncodedSize();
  std::string buf(static_cast<std::size_t>(size), '\0');
  msg.encode(buf.data(), 0, size);
  ev.datalen = size;
  ev.data = buf.data();
  if (out.writeEvent(&ev) != 0) throw InputError("--replay-out: cannot write");
}

}  // namespace

std::string describe_io() {
  namespace ch = channel;
  nlohmann::json doc = {
      {"node", "zimp-controller"},
      {"build", {{"version", project_version()}, {"git_commit", git_commit()}}},
      {"event_source", "zimp-controller"},
      {"tick", ch::kAliengoState},
      {"inputs",
       {channel_json<aliengo_state_t>(ch::kAliengoState), channel_json<arm_state_t>(ch::kArmState),
        channel_json<wrench_t>(ch::kWrench),
        channel_json<teleop_t>(ch::kTeleop), channel_json<terrain_t>(ch::kTerrain)}},
      {"outputs",
       {channel_json<event_t>(ch::kEvent), channel_json<gait_t>(ch::kGait), channel_json<plan_t>(ch::kPlan),
        channel_json<aliengo_command_t>(ch::kAliengoCommand)}},
      {"tick_output", ch::kAliengoCommand},
      {"machine_measurements", kMachineMeasurements},
      {"recorded_prefix", kRecordedPrefix},
      {"config_options", {{"controller", "--config"}, {"robot", "--robot"}, {"gait", "--gait"}}},
      {"replay_options", {"--replay-feed", "--replay-out"}}};
  return doc.dump(2);
}

void replay_feed(ControllerParams params, const std::string& feed_path, const std::string& out_path) {
  lcm::LogFile feed(feed_path, "r");
  if (!feed.good()) throw InputError("--replay-feed '" + feed_path + "': cannot open");
  lcm::LogFile out(out_path, "w");
  if (!out.good()) throw InputError("--replay-out '" + out_path + "': cannot create");
  ControllerNode node(std::move(params));
  std::optional<double> recorded_solve_time_s;  // of the recorded plan of the coming tick
  auto refuse = [&](const std::string& channel, int size) {
    write_message(out, channel::kEvent, node.refused(channel, static_cast<std::size_t>(size)));
  };
  auto feed_one = [&](const std::string& channel, const void* data, int size, auto on_message, auto tag) {
    using T = typename decltype(tag)::type;
    T m;
    if (safe_decode(data, static_cast<std::size_t>(size), m)) {
      on_message(m);
    } else {
      refuse(channel, size);
    }
  };
  namespace ch = channel;
  while (const lcm::LogEvent* ev = feed.readNextEvent()) {
    const std::string& c = ev->channel;
    if (c == std::string(kRecordedPrefix) + ch::kPlan) {
      plan_t p;
      if (safe_decode(ev->data, static_cast<std::size_t>(ev->datalen), p)) recorded_solve_time_s = p.solve_time_s;
    } else if (c == ch::kAliengoState) {
      aliengo_state_t s;
      if (!safe_decode(ev->data, static_cast<std::size_t>(ev->datalen), s)) {
        refuse(c, ev->datalen);
        continue;
      }
      const NodeOutputs o = node.on_state(s, recorded_solve_time_s);
      recorded_solve_time_s.reset();
      for (const auto& e : o.events) write_message(out, ch::kEvent, e);
      if (o.gait) write_message(out, ch::kGait, *o.gait);
      if (o.plan) write_message(out, ch::kPlan, *o.plan);
      write_message(out, ch::kAliengoCommand, o.command);
    } else if (c == ch::kArmState) {
      feed_one(c, ev->data, ev->datalen, [&](const arm_state_t& m) { node.on_arm(m); }, std::type_identity<arm_state_t>{});
    } else if (c == ch::kWrench) {
      feed_one(c, ev->data, ev->datalen, [&](const wrench_t& m) { node.on_wrench(m); }, std::type_identity<wrench_t>{});
    } else if (c == ch::kTeleop) {
      feed_one(c, ev->data, ev->datalen, [&](const teleop_t& m) { node.on_teleop(m); }, std::type_identity<teleop_t>{});
    } else if (c == ch::kTerrain) {
      feed_one(c, ev->data, ev->datalen, [&](const terrain_t& m) { node.on_terrain(m); }, std::type_identity<terrain_t>{});
    }
  }
}

}  // namespace zimp::controller
