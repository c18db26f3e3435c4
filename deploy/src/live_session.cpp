// The live session (live_session.hpp): the nodes of DESIGN.md's data flow with the bridge in
// the sim's place, through the one harness `zimp session` uses.
#include "zimp/deploy/live_session.hpp"

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "zimp/common/config_files.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"
#include "zimp/channels.hpp"
#include "zimp/core/config.hpp"
#include "zimp/deploy/bridge.hpp"
#include "zimp/replay/harness.hpp"
#include "zimp/replay/session.hpp"
#include "utc_time.hpp"

namespace zimp::deploy {
namespace fs = std::filesystem;

namespace {

#ifdef ZIMP_BRIDGE_BINARY
constexpr const char* kBuiltBridge = ZIMP_BRIDGE_BINARY;
#else
constexpr const char* kBuiltBridge = nullptr;
#endif


}  // namespace

std::string bridge_binary() {
  if (const char* e = std::getenv("ZIMP_BRIDGE_BIN"); e != nullptr && *e != '\0') return e;
  if (kBuiltBridge != nullptr && fs::exists(kBuiltBridge)) return kBuiltBridge;
  return "zimp-bridge";
}

nlohmann::json LiveSessionResult::to_json() const {
  nlohmann::json j = {{"out", out_dir},           {"log", log},       {"lcm_url", lcm_url},
                      {"wall_time_s", wall_time_s}, {"recorder_drops", recorder_drops},
                      {"recorder_gaps", recorder_gaps}, {"processes", processes}};
  if (!bridge.is_null()) j["bridge"] = bridge;
  if (!failure.empty()) j["failure"] = failure;
  return j;
}

LiveSessionResult run_live_session(const LiveSessionOptions& o) {
  const LiveOptions& c = o.checked;
  if (c.link != "sim" && c.link != "unitree") throw InputError("zimp live: --link " + c.link + ": expected sim or unitree");
  const bool robot = c.link == "unitree";
  const replay::ScenarioFacts sc = replay::describe_scenario(replay::sim_binary(), c.scenario);
  LiveSessionResult r;
  r.out_dir = o.out_dir.empty() ? "out/live/" + utc_now("%Y%m%dT%H%M%SZ") : o.out_dir;
  make_directories(r.out_dir);
  r.log = (fs::path(r.out_dir) / "live.lcmlog").string();

  replay::HarnessOptions h;
  h.out_dir = r.out_dir;
  h.stall_timeout_s = o.stall_timeout_s;
  h.time_limit_s = 60.0 + 2.0 * sc.duration_s;  // realtime: the scenario's duration
  recorder::RecorderOptions& ro = h.recorder;
  ro.output = r.log;
  // The scenario first, as zimp session records it (zimp replay describes the first recorded
  // config as the scenario, and takes each node's config roles from it), then the promoted
  // config and the bridge's (and on the robot the link's).
  std::vector<std::string> configs = sc.config_files;
  configs.push_back(c.config);
  configs.push_back(c.bridge_config);
  if (robot) configs.push_back(c.unitree_config);
  ro.config_paths = configs_and_what_they_name(configs);
  ro.scenario = sc.name;
  ro.source = robot ? "hardware" : "sim";  // on the sim link the bridge's robot is zimp-sim
  ro.robot = sc.robot;
  ro.session_id = "live-" + sc.name + "-" + utc_now("%Y%m%dT%H%M%SZ");
  ro.note = "zimp live --link " + c.link;
  ro.status_channel = channel::kRecorderStatus;  // for the operator's terminal
  // The promoted config as promoted (its own robot and gait files); the scenario says the load.
  const replay::NodeSpec ctl{"controller",
                             {c.controller, "--config", c.config, "--payload", sc.role("payload"), "--regime", sc.regime},
                             channel::kAliengoCommand, false, 0.0, true};
  // The sim link ends with the scenario. On the robot the bridge commands for the scenario's
  // duration, then lies the robot down and ends (it always stops so there): the harness gives it
  // the time that takes and signals it alone (stops_in_order: a Ctrl-C is passed on once).
  replay::NodeSpec bridge{"bridge",
                          {bridge_binary(), "--config", c.bridge_config, "--link", "sim", "--scenario", c.scenario, "--json"},
                          channel::kAliengoState, true, 0.0};
  if (robot) {
    const SupervisorParams& sup = load_bridge_config(c.bridge_config).supervisor;
    bridge.argv = {bridge_binary(), "--config", c.bridge_config, "--link", "unitree", "--unitree-config", c.unitree_config,
                   "--stop-after", exact_number_text(sc.duration_s), "--json"};
    bridge.stop_grace_s = sup.damping_s + sup.lie_down_s + 2.0;
    bridge.stops_in_order = true;
  }
  // On the robot no ARM_STATE comes (deploy/README.md "The Unitree link"): no observer then.
  if (!sc.observer_config.empty() && !robot) {
    const replay::NodeSpec obs{"observer",
                               {replay::observer_binary(), "--config", sc.observer_config, "--arm", sc.arm_config, "--payload",
                                sc.role("payload"), "--regime", sc.regime},
                               channel::kWrench, false, 0.0, true};
    h.nodes = {ctl, obs, bridge};
  } else {
    h.nodes = {ctl, bridge};
  }
  for (const replay::NodeSpec& n : h.nodes) ro.builds.push_back(recorder::this_build(n.argv[0]));
  std::cerr << "zimp live: controller, " << (sc.observer_config.empty() || robot ? "" : "observer, ") << "bridge (" << c.link << " link, " << c.scenario
            << ", " << sc.duration_s << " s) and the recorder into " << r.log << "\n";

  const replay::HarnessResult hr = replay::run_harness(h);
  r.lcm_url = hr.lcm_url;
  r.wall_time_s = hr.wall_time_s;
  r.failure = hr.failure;
  r.recorder_drops = static_cast<long>(hr.recorder.drops);
  r.recorder_gaps = static_cast<long>(hr.recorder.gaps);
  for (const replay::NodeRecord& n : hr.nodes) {
    r.processes.push_back({{"name", n.name}, {"argv", n.argv}, {"pid", n.pid},
                           {"exit", n.status ? n.status->describe() : std::string("not started")}});
  }
  // The bridge's own summary (its --json): how the run ended, the loop's timing, the supervisor.
  const fs::path summary = fs::path(r.out_dir) / "bridge.out";
  std::error_code ec;
  if (fs::exists(summary, ec) && fs::file_size(summary, ec) > 0) {
    try {
      r.bridge = parse_json(read_text_file(summary.string()), summary.string());
    } catch (const InputError&) {
      // a bridge that died mid-line: the harness's failure names it
    }
  }
  if (r.failure.empty() && r.bridge.is_object() && !r.bridge.value("fault", std::string()).empty()) {
    r.failure = "supervisor fault: " + r.bridge.value("fault", std::string()) + " (ended " + r.bridge.value("supervisor_mode", "?") + ")";
  }
  write_text_file((fs::path(r.out_dir) / "live.json").string(), r.to_json().dump(2) + "\n");
  std::cerr << "zimp live: "
            << (r.failure.empty() ? "ran to the end, " + (r.bridge.is_object() ? r.bridge.value("end", std::string("?")) : std::string("?")) +
                                        ", supervisor " +
                                        (r.bridge.is_object() ? r.bridge.value("supervisor_mode", std::string("?")) : std::string("?"))
                                  : "FAILED: " + r.failure)
            << "; log " << r.log << "\n";
  return r;
}

}  // namespace zimp::deploy
