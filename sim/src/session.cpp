#include "zimp/sim/session.hpp"

#include <lcm/lcm-cpp.hpp>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <thread>

#include "zimp/channels.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/recorder/log_reader.hpp"
#include "zimp/recorder/recorder.hpp"
#include "zimp/common/sha256.hpp"
#include "zimp/sim/scenario.hpp"
#include "zimp/sim/sim_node.hpp"

extern char** environ;

namespace zimp::sim {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr double kStartupPause = 0.5;  // s for the controller to subscribe before the sim starts
constexpr double kDrainPause = 0.3;    // s for the recorder to receive the sim's last messages

std::string binary_path(const char* env, const char* built, const char* name) {
  if (const char* e = std::getenv(env); e != nullptr && *e != '\0') return e;
  if (built != nullptr && fs::exists(built)) return built;
  return name;  // from PATH
}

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
#ifndef ZIMP_GIT_COMMIT
#define ZIMP_GIT_COMMIT "unknown"
#endif
#ifndef ZIMP_PROJECT_VERSION
#define ZIMP_PROJECT_VERSION "unknown"
#endif

struct Process {
  std::string name;
  std::vector<std::string> argv;
  std::string output;  // its stdout and stderr go here
  pid_t pid = -1;
  int exit_code = -1;
};

void start(Process& p) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, p.output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> args;
  for (std::string& a : p.argv) args.push_back(a.data());
  args.push_back(nullptr);
  const int rc = posix_spawnp(&p.pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error(p.name + ": cannot start '" + p.argv[0] + "' (" + std::strerror(rc) + ")");
}

// Waits up to `timeout_s`; true when it exited (exit_code set).
bool wait_for(Process& p, double timeout_s) {
  const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (true) {
    int status = 0;
    const pid_t r = waitpid(p.pid, &status, WNOHANG);
    if (r == p.pid) {
      p.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return true;
    }
    if (Clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void stop(Process& p) {
  if (p.pid <= 0 || p.exit_code >= 0) return;
  kill(p.pid, SIGINT);
  if (wait_for(p, 5.0)) return;
  kill(p.pid, SIGKILL);
  wait_for(p, 5.0);
}

template <typename T>
bool decode(const recorder::LogEvent& ev, T& msg) {
  return msg.decode(ev.data, 0, static_cast<int>(ev.size)) == static_cast<int>(ev.size);
}

// What the log says about the run: the end, falls, the base's way along its start heading.
void summarize(const std::string& log, SessionResult& r) {
  recorder::LogReader reader(log);
  std::optional<aliengo_state_t> first, last;
  while (const recorder::LogEvent* ev = reader.next()) {
    if (ev->channel == channel::kAliengoState) {
      aliengo_state_t s;
      if (!decode(*ev, s)) continue;
      if (!first) first = s;
      last = s;
    } else if (ev->channel == channel::kEvent) {
      event_t e;
      if (!decode(*ev, e) || e.source != kNodeName) continue;
      if (e.kind == "fall") r.fell = true;
      if (e.kind == "sim_end") r.commands_rejected = std::lround(e.value);
    }
  }
  if (!first) throw std::runtime_error(log + ": no " + std::string(channel::kAliengoState) + " recorded");
  r.sim_time_s = static_cast<double>(last->utime) * 1e-6;
  const double span = static_cast<double>(last->utime - first->utime) * 1e-6;
  const Quat q0(first->base_orientation[0], first->base_orientation[1], first->base_orientation[2], first->base_orientation[3]);
  Vec3 heading = q0 * Vec3::UnitX();
  heading.z() = 0.0;
  const Vec3 way(last->base_position[0] - first->base_position[0], last->base_position[1] - first->base_position[1], 0.0);
  r.mean_forward_speed_mps = span > 0 && heading.norm() > 0 ? way.dot(heading.normalized()) / span : 0.0;
}

}  // namespace

// The ZIMP_SESSION event's configs: every file the scenario names.
std::vector<std::string> config_paths(const Scenario& sc) {
  std::vector<std::string> paths = {sc.file.name, sc.robot_file.name, sc.arm_file.name};
  for (const ConfigFile& f : sc.other_files) paths.push_back(f.name);
  return paths;
}

SessionResult run_session(const SessionOptions& o) {
  const Scenario sc = load_scenario(o.scenario_path);
  fs::create_directories(o.out_dir);
  SessionResult r;
  r.log_path = (fs::path(o.out_dir) / "session.lcmlog").string();
  r.manifest_path = r.log_path + ".json";  // the recorder's manifest
  r.recorder = "recorder::Recorder (in-process)";
  r.controller = "zimp-controller";
  const std::string terrain_path = (fs::path(o.out_dir) / "terrain.bt").string();
  {
    const Plant plant(sc.plant_config());  // the terrain the sim will have, for the checks
    write_terrain_octree(plant.height_map(), 0.05, 3.0, terrain_path);
  }

  // The port stays ours until the session returns: parallel sessions never hear each other.
  std::optional<LcmPortReservation> port;
  if (o.lcm_url.empty()) port.emplace(LcmPortReservation::reserve());
  recorder::RecorderOptions ro;
  ro.lcm_url = port ? port->url() : o.lcm_url;
  ro.output = r.log_path;
  ro.config_paths = config_paths(sc);
  ro.scenario = sc.name;
  ro.source = "sim";
  ro.robot = sc.robot.name;
  // Names the scenario and the output folder, so a rerun into the same folder has the same id.
  ro.session_id = sc.name + "-" + sha256_hex(sc.file.text).substr(0, 12) + "-" +
                  fs::path(o.out_dir).lexically_normal().filename().string();

  std::vector<Process> procs(2);
  Process& ctl = procs[0];
  Process& sim = procs[1];
  ctl = {"controller", {binary_path("ZIMP_CONTROLLER_BIN", kBuiltController, "zimp-controller"), "--config",
                        sc.controller_config, "--robot", sc.robot_file.name, "--lcm-url", ""},
         o.out_dir + "/controller.out"};
  if (!sc.gait_config.empty()) {
    ctl.argv.push_back("--gait");
    ctl.argv.push_back(sc.gait_config);
  }
  sim = {"sim", {binary_path("ZIMP_SIM_BIN", kBuiltSim, "zimp-sim"), "--config", o.scenario_path, "--lcm-url", ""},
         o.out_dir + "/sim.out"};
  for (const Process& p : procs) ro.builds.push_back({p.argv[0], ZIMP_PROJECT_VERSION, ZIMP_GIT_COMMIT});

  const auto wall_start = Clock::now();
  recorder::Recorder rec(ro);
  rec.start();  // subscribes and writes ZIMP_SESSION first
  r.lcm_url = rec.lcm_url();
  ctl.argv[6] = r.lcm_url;  // the "--lcm-url" values, known once the recorder has opened it
  sim.argv[4] = r.lcm_url;
  auto cleanup = [&] {
    for (auto it = procs.rbegin(); it != procs.rend(); ++it) stop(*it);
  };
  try {
    start(ctl);
    std::this_thread::sleep_for(std::chrono::duration<double>(kStartupPause));
    if (wait_for(ctl, 0.0)) {
      throw std::runtime_error("controller: exited at start with code " + std::to_string(ctl.exit_code) + " (see " +
                               ctl.output + ")");
    }
    start(sim);
    // Lockstep runs as fast as the machine allows; realtime takes the scenario's duration.
    const double limit = 60.0 + 50.0 * sc.duration;
    if (!wait_for(sim, limit)) throw std::runtime_error("sim: still running after " + std::to_string(limit) + " s");
    std::this_thread::sleep_for(std::chrono::duration<double>(kDrainPause));
  } catch (...) {
    cleanup();
    rec.stop();
    throw;
  }
  cleanup();
  const nlohmann::json recorder_manifest = rec.stop();
  const recorder::RecorderStatus status = rec.status();
  r.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  if (sim.exit_code != 0) {
    throw std::runtime_error("sim: exited with code " + std::to_string(sim.exit_code) + " (see " + sim.output + ")");
  }
  summarize(r.log_path, r);
  r.recorder_drops = static_cast<long>(status.drops);
  r.recorder_gaps = static_cast<long>(status.gaps);

  // The runner's own record beside the recorder's manifest: how the session was run.
  nlohmann::json run = {
      {"session_id", ro.session_id},
      {"scenario", o.scenario_path},
      {"log", r.log_path},
      {"manifest", r.manifest_path},
      {"terrain_octree", terrain_path},
      {"lcm_url", r.lcm_url},
      {"timing", to_string(sc.timing)},
      {"recorder", r.recorder},
      {"recorder_drops", r.recorder_drops},
      {"recorder_gaps", r.recorder_gaps},
      {"controller", r.controller},
      {"observer", "none (zimp-observer has not landed)"},
      {"fell", r.fell},
      {"sim_time_s", r.sim_time_s},
      {"wall_time_s", r.wall_time_s},
      {"mean_forward_speed_mps", r.mean_forward_speed_mps},
      {"commands_rejected", r.commands_rejected}};
  nlohmann::json processes = nlohmann::json::array();
  for (const Process& p : procs) processes.push_back({{"name", p.name}, {"argv", p.argv}, {"exit_code", p.exit_code}, {"output", p.output}});
  run["processes"] = processes;
  (void)recorder_manifest;  // written by the recorder beside the log
  std::ofstream(fs::path(o.out_dir) / "session.json") << run.dump(2) << "\n";
  return r;
}

}  // namespace zimp::sim
