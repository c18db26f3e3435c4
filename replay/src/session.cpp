#include "zimp/replay/session.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "zimp/channels.hpp"
#include "zimp/common/config_files.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"
#include "zimp/core/types.hpp"
#include "zimp/recorder/log_reader.hpp"
#include "zimp/safe_decode.hpp"

namespace zimp::replay {
namespace {

namespace fs = std::filesystem;

constexpr double kDrainPause = 0.3;    // s for the recorder to receive the sim's last messages
constexpr const char* kSimNodeName = "zimp-sim";  // the source of the sim's ZIMP_EVENTs

#ifdef ZIMP_SIM_BINARY
constexpr const char* kBuiltSim = ZIMP_SIM_BINARY;
#else
constexpr const char* kBuiltSim = nullptr;
#endif
#ifdef ZIMP_CONTROLLER_BINARY
constexpr const char* kBuiltController = ZIMP_CONTROLLER_BINARY;
#else
constexpr const char* kBuiltController = nullptr;
#endif
#ifdef ZIMP_OBSERVER_BINARY
constexpr const char* kBuiltObserver = ZIMP_OBSERVER_BINARY;
#else
constexpr const char* kBuiltObserver = nullptr;
#endif

std::string binary_path(const char* env, const char* built, const char* name) {
  if (const char* e = std::getenv(env); e != nullptr && *e != '\0') return e;
  if (built != nullptr && fs::exists(built)) return built;
  return name;  // from PATH
}

// What the log says about the run: the end, falls, the base's way along its start heading; and
// the terrain the sim published, as OUT/terrain.bt for the checks.
void summarize(const std::string& log, const std::string& terrain_path, SessionResult& r) {
  recorder::LogReader reader(log);
  std::optional<aliengo_state_t> first, last;
  bool terrain_written = false;
  while (const recorder::LogEvent* ev = reader.next()) {
    if (ev->channel == channel::kAliengoState) {
      aliengo_state_t s;
      if (!safe_decode(ev->data, ev->size, s)) continue;
      if (!first) first = s;
      last = s;
    } else if (ev->channel == channel::kEvent) {
      event_t e;
      if (!safe_decode(ev->data, ev->size, e) || e.source != kSimNodeName) continue;
      if (e.kind == "fall") r.fell = true;
      if (e.kind == "sim_end") r.commands_rejected = std::lround(e.value);
    } else if (ev->channel == channel::kTerrain && !terrain_written) {
      terrain_t t;
      if (!safe_decode(ev->data, ev->size, t)) continue;
      write_text_file(terrain_path, std::string(t.octree.begin(), t.octree.end()));
      terrain_written = true;
    }
  }
  if (!first) return;
  r.sim_time_s = static_cast<double>(last->utime) * 1e-6;
  const double span = static_cast<double>(last->utime - first->utime) * 1e-6;
  const Quat q0(first->base_orientation[0], first->base_orientation[1], first->base_orientation[2], first->base_orientation[3]);
  Vec3 heading = q0 * Vec3::UnitX();
  heading.z() = 0.0;
  const Vec3 way(last->base_position[0] - first->base_position[0], last->base_position[1] - first->base_position[1], 0.0);
  r.mean_forward_speed_mps = span > 0 && heading.norm() > 0 ? way.dot(heading.normalized()) / span : 0.0;
}

nlohmann::json processes_json(const std::vector<NodeRecord>& nodes) {
  nlohmann::json processes = nlohmann::json::array();
  for (const NodeRecord& n : nodes) {
    nlohmann::json p = {{"name", n.name}, {"argv", n.argv}, {"pid", n.pid}, {"stdout", n.stdout_path}, {"stderr", n.stderr_path}};
    if (n.status) {
      p["exit_code"] = n.status->shell_code();
      p["exit"] = n.status->describe();
    }
    processes.push_back(p);
  }
  return processes;
}

// The in-process execution: the recorder without a bus, the injected runner in this thread.
HarnessResult run_in_process(const SessionOptions& o, const ScenarioFacts& sc, recorder::RecorderOptions ro,
                             const std::string& record_path, const nlohmann::json& run) {
  ro.lcm_url.clear();
  recorder::Recorder rec(ro);
  const auto t0 = std::chrono::steady_clock::now();
  rec.start();
  nlohmann::json running = run;
  running["status"] = "running";
  write_text_file(record_path, running.dump(2) + "\n");
  HarnessResult hr;
  try {
    hr.failure = o.in_process({o.scenario_path, sc.controller_config, sc.robot_config, sc.gait_config, sc.observer_config,
                               sc.arm_config, sc.regime, sc.payload_kg, &rec});
  } catch (...) {
    rec.stop();  // the log up to the failure stays, closed, with its manifest
    throw;
  }
  rec.stop();
  hr.recorder = rec.status();
  hr.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return hr;
}

}  // namespace

ScenarioFacts describe_scenario(const std::string& sim, const std::string& scenario) {
  const CapturedRun run = run_captured("sim", {sim, "--config", scenario, "--describe"});
  const ExitStatus& status = run.status;
  const std::string& out = run.out;
  std::string line = run.last_error_line;
  if (!status.ok()) {
    const std::string prefix = std::string(kSimNodeName) + ": ";
    if (line.rfind(prefix, 0) == 0) line = line.substr(prefix.size());
    if (status.code == kExitBadInput) throw InputError(line);
    throw InputError("sim: --describe " + status.describe() + (line.empty() ? "" : ": " + line));
  }
  const nlohmann::json j = parse_json(out, sim + " --describe");
  ScenarioFacts f;
  try {
    f.name = j.at("name").get<std::string>();
    f.robot = j.at("robot").get<std::string>();
    f.timing = j.at("timing").get<std::string>();
    f.controller_config = j.at("controller_config").get<std::string>();
    f.robot_config = j.at("robot_config").get<std::string>();
    f.gait_config = j.at("gait_config").get<std::string>();
    f.observer_config = j.at("observer_config").get<std::string>();
    f.arm_config = j.at("arm_config").get<std::string>();
    f.payload_kg = j.at("payload_kg").get<double>();
    f.regime = j.at("regime").get<std::string>();
    f.sha256 = j.at("sha256").get<std::string>();
    f.duration_s = j.at("duration_s").get<double>();
    f.config_files = j.at("config_files").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(sim + " --describe: " + e.what());
  }
  return f;
}

std::string ScenarioFacts::role(const std::string& which) const {
  if (which == "controller") return controller_config;
  if (which == "robot") return robot_config;
  if (which == "gait") return gait_config;
  if (which == "observer") return observer_config;
  if (which == "arm") return arm_config;
  if (which == "payload") return nlohmann::json(payload_kg).dump();  // shortest text that reads back the same double
  if (which == "regime") return regime;
  return "";
}

std::string sim_binary() { return binary_path("ZIMP_SIM_BIN", kBuiltSim, "zimp-sim"); }
std::string controller_binary() { return binary_path("ZIMP_CONTROLLER_BIN", kBuiltController, "zimp-controller"); }
std::string observer_binary() { return binary_path("ZIMP_OBSERVER_BIN", kBuiltObserver, "zimp-observer"); }

SessionResult run_session(const SessionOptions& o) {
  const std::string sim = sim_binary(), controller = controller_binary();
  const ScenarioFacts sc = describe_scenario(sim, o.scenario_path);
  const bool in_process = o.execution == Execution::InProcess ||
                          (o.execution == Execution::Auto && sc.timing == "lockstep" && o.in_process);
  if (in_process && sc.timing != "lockstep") {
    throw InputError(o.scenario_path + ": timing " + sc.timing + " runs the node binaries (--execution processes)");
  }
  if (in_process && !o.in_process) throw InputError("--execution in-process: this build has no in-process runner");
  make_directories(o.out_dir);
  SessionResult r;
  r.log_path = (fs::path(o.out_dir) / "session.lcmlog").string();
  r.manifest_path = r.log_path + ".json";  // the recorder's manifest
  r.recorder = "recorder::Recorder (in-process)";
  r.controller = in_process ? "controller::ControllerNode (in-process)" : "zimp-controller";
  const bool observed = !sc.observer_config.empty();
  r.observer = !observed ? "none (the scenario names no observer config)"
               : in_process ? "controller::ObserverNode (in-process)"
                            : "zimp-observer";
  r.execution = in_process ? "in_process" : "processes";
  const std::string terrain_path = (fs::path(o.out_dir) / "terrain.bt").string();
  const std::string record_path = (fs::path(o.out_dir) / "session.json").string();

  HarnessOptions h;
  h.out_dir = o.out_dir;
  h.lcm_url = o.lcm_url;
  h.stall_timeout_s = o.stall_timeout_s;
  h.drain_s = kDrainPause;
  // Lockstep runs as fast as the machine allows; realtime takes the scenario's duration.
  h.time_limit_s = 60.0 + 50.0 * sc.duration_s;
  recorder::RecorderOptions& ro = h.recorder;
  ro.output = r.log_path;
  // The scenario's configs and, in turn, every file they name (a controller config's gait when
  // the scenario names none): a replay or a resim finds each where its config says.
  ro.config_paths = configs_and_what_they_name(sc.config_files);
  ro.scenario = sc.name;
  ro.source = "sim";
  ro.robot = sc.robot;
  // Names the scenario and the output folder, so a rerun into the same folder has the same id.
  ro.session_id = sc.name + "-" + sc.sha256.substr(0, 12) + "-" + fs::path(o.out_dir).lexically_normal().filename().string();
  NodeSpec ctl{"controller",
               {controller, "--config", sc.controller_config, "--robot", sc.robot_config, "--payload", sc.role("payload"),
                "--regime", sc.regime},
               channel::kAliengoCommand, false, 0.0, true};
  if (!sc.gait_config.empty()) {
    ctl.argv.push_back("--gait");
    ctl.argv.push_back(sc.gait_config);
  }
  if (sc.timing == "lockstep") {  // the sim waits: a solve is late by its own CPU time, not the machine's load
    ctl.argv.push_back("--solve-clock");
    ctl.argv.push_back("thread-cpu");
  }
  const NodeSpec sim_node{"sim", {sim, "--config", o.scenario_path}, channel::kAliengoState, true, 0.0};
  if (observed) {
    // In lockstep the controller answers a state once the observer's wrench of that state is in,
    // so each tick's step sees its own tick's ZIMP_WRENCH in any timing (two runs, one log).
    if (sc.timing == "lockstep") ctl.argv.push_back("--wait-for-wrench");
    const NodeSpec obs{"observer",
                       {observer_binary(), "--config", sc.observer_config, "--arm", sc.arm_config, "--payload",
                        sc.role("payload"), "--regime", sc.regime},
                       channel::kWrench, false, 0.0, true};
    h.nodes = {ctl, obs, sim_node};
  } else {
    h.nodes = {ctl, sim_node};
  }
  for (const NodeSpec& n : h.nodes) ro.builds.push_back(recorder::this_build(n.argv[0]));

  nlohmann::json run = {{"session_id", ro.session_id},
                        {"scenario", o.scenario_path},
                        {"log", r.log_path},
                        {"manifest", r.manifest_path},
                        {"terrain_octree", terrain_path},
                        {"timing", sc.timing},
                        {"execution", r.execution},
                        {"recorder", r.recorder},
                        {"controller", r.controller},
                        {"observer", r.observer}};
  // A record while it runs, so that even a session killed with -9 names its processes.
  h.on_started = [&](const std::vector<NodeRecord>& nodes) {
    nlohmann::json running = run;
    running["status"] = "running";
    running["processes"] = processes_json(nodes);
    write_text_file(record_path, running.dump(2) + "\n");
  };

  HarnessResult hr;
  if (in_process) {
    hr = run_in_process(o, sc, h.recorder, record_path, run);
  } else {
    hr = run_harness(h);
  }
  r.lcm_url = hr.lcm_url;
  r.wall_time_s = hr.wall_time_s;
  r.failure = hr.failure;
  r.recorder_drops = static_cast<long>(hr.recorder.drops);
  r.recorder_gaps = static_cast<long>(hr.recorder.gaps);
  summarize(r.log_path, terrain_path, r);

  run["status"] = r.failure.empty() ? "finished" : "failed";
  if (!r.failure.empty()) run["failure"] = r.failure;
  run["lcm_url"] = r.lcm_url;
  run["recorder_drops"] = r.recorder_drops;
  run["recorder_gaps"] = r.recorder_gaps;
  run["fell"] = r.fell;
  run["sim_time_s"] = r.sim_time_s;
  run["wall_time_s"] = r.wall_time_s;
  run["mean_forward_speed_mps"] = r.mean_forward_speed_mps;
  run["commands_rejected"] = r.commands_rejected;
  run["processes"] = processes_json(hr.nodes);
  write_text_file(record_path, run.dump(2) + "\n");
  return r;
}

}  // namespace zimp::replay
