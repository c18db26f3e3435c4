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
#include <stdexcept>
#include <thread>

#include "zimp/channels.hpp"
#include "zimp/recorder/log_reader.hpp"
#include "zimp/recorder/sha256.hpp"
#include "zimp/sim/scenario.hpp"
#include "zimp/sim/sim_node.hpp"

extern char** environ;

namespace zimp::sim {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The log is written by LCM's own lcm-logger until recorder/'s in-process Recorder lands (the
// recorder engineer owns recording; this part does not write its own).
constexpr const char* kRecorderBinary = "lcm-logger";
constexpr double kStartupPause = 0.5;  // s for the recorder and the controller to subscribe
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

config_file_t config_entry(const ConfigFile& f) {
  config_file_t c;
  c.name = f.name;
  c.text = f.text;
  c.sha256 = recorder::sha256_hex(f.text);
  return c;
}

session_t session_message(const Scenario& sc, const std::string& session_id, const std::vector<Process>& procs) {
  session_t s;
  s.utime = 0;
  s.seq = 0;
  s.session_id = session_id;
  s.source = session_t::SOURCE_SIM;
  s.robot = sc.robot.name;
  s.scenario = sc.name;
  s.note = "";
  s.piece = 0;
  s.channel_regex = ".*";
  s.channel_regex_inverted = false;
  s.configs.push_back(config_entry(sc.file));
  s.configs.push_back(config_entry(sc.robot_file));
  s.configs.push_back(config_entry(sc.arm_file));
  for (const ConfigFile& f : sc.other_files) s.configs.push_back(config_entry(f));
  s.n_configs = static_cast<std::int32_t>(s.configs.size());
  for (const Process& p : procs) {
    build_id_t b;
    b.binary = p.argv[0];
    b.version = ZIMP_PROJECT_VERSION;
    b.git_commit = ZIMP_GIT_COMMIT;
    s.builds.push_back(b);
  }
  s.n_builds = static_cast<std::int32_t>(s.builds.size());
  return s;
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

std::string private_lcm_url() {
  const auto pid = static_cast<unsigned>(getpid());
  return "udpm://239.255.76." + std::to_string(1 + pid % 250) + ":" + std::to_string(20000 + pid % 20000) + "?ttl=0";
}

SessionResult run_session(const SessionOptions& o) {
  const Scenario sc = load_scenario(o.scenario_path);
  fs::create_directories(o.out_dir);
  SessionResult r;
  r.lcm_url = o.lcm_url.empty() ? private_lcm_url() : o.lcm_url;
  r.log_path = (fs::path(o.out_dir) / "session.lcmlog").string();
  r.manifest_path = (fs::path(o.out_dir) / "manifest.json").string();
  r.recorder = std::string(kRecorderBinary) + " (LCM's logger; recorder/'s Recorder has not landed yet)";
  r.controller = "zimp-controller";
  const std::string terrain_path = (fs::path(o.out_dir) / "terrain.bt").string();
  {
    const Plant plant(sc.plant_config());  // the terrain the sim will have, for the checks
    write_terrain_octree(plant.height_map(), 0.05, 3.0, terrain_path);
  }
  const std::string session_id =
      sc.name + "-" + recorder::sha256_hex(sc.file.text).substr(0, 12) + "-" + fs::path(o.out_dir).filename().string();

  std::vector<Process> procs(3);
  Process& rec = procs[0];
  Process& ctl = procs[1];
  Process& sim = procs[2];
  rec = {"recorder", {kRecorderBinary, "-q", "-f", "--lcm-url=" + r.lcm_url, r.log_path}, o.out_dir + "/recorder.out"};
  ctl = {"controller", {binary_path("ZIMP_CONTROLLER_BIN", kBuiltController, "zimp-controller"), "--config",
                        sc.controller_config, "--robot", sc.robot_file.name, "--lcm-url", r.lcm_url},
         o.out_dir + "/controller.out"};
  if (!sc.gait_config.empty()) {
    ctl.argv.push_back("--gait");
    ctl.argv.push_back(sc.gait_config);
  }
  sim = {"sim", {binary_path("ZIMP_SIM_BIN", kBuiltSim, "zimp-sim"), "--config", o.scenario_path, "--lcm-url", r.lcm_url},
         o.out_dir + "/sim.out"};

  const auto wall_start = Clock::now();
  auto cleanup = [&] {
    for (auto it = procs.rbegin(); it != procs.rend(); ++it) stop(*it);
  };
  try {
    start(rec);
    start(ctl);
    std::this_thread::sleep_for(std::chrono::duration<double>(kStartupPause));
    for (Process* p : {&rec, &ctl}) {
      if (wait_for(*p, 0.0)) throw std::runtime_error(p->name + ": exited at start with code " + std::to_string(p->exit_code) + " (see " + p->output + ")");
    }
    {
      lcm::LCM lcm(r.lcm_url);
      if (!lcm.good()) throw std::runtime_error("LCM URL '" + r.lcm_url + "': cannot open");
      const session_t s = session_message(sc, session_id, procs);
      lcm.publish(channel::kSession, &s);
    }
    start(sim);
    // Lockstep runs as fast as the machine allows; realtime takes the scenario's duration.
    const double limit = 60.0 + 50.0 * sc.duration;
    if (!wait_for(sim, limit)) throw std::runtime_error("sim: still running after " + std::to_string(limit) + " s");
    std::this_thread::sleep_for(std::chrono::duration<double>(kDrainPause));
  } catch (...) {
    cleanup();
    throw;
  }
  cleanup();
  r.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  if (sim.exit_code != 0) {
    throw std::runtime_error("sim: exited with code " + std::to_string(sim.exit_code) + " (see " + sim.output + ")");
  }
  summarize(r.log_path, r);

  nlohmann::json manifest = {
      {"session_id", session_id},
      {"scenario", o.scenario_path},
      {"log", r.log_path},
      {"log_sha256", recorder::sha256_file(r.log_path)},
      {"terrain_octree", terrain_path},
      {"lcm_url", r.lcm_url},
      {"timing", to_string(sc.timing)},
      {"recorder", r.recorder},
      {"controller", r.controller},
      {"observer", "none (zimp-observer has not landed)"},
      {"fell", r.fell},
      {"sim_time_s", r.sim_time_s},
      {"wall_time_s", r.wall_time_s},
      {"mean_forward_speed_mps", r.mean_forward_speed_mps},
      {"commands_rejected", r.commands_rejected}};
  nlohmann::json processes = nlohmann::json::array();
  for (const Process& p : procs) processes.push_back({{"name", p.name}, {"argv", p.argv}, {"exit_code", p.exit_code}, {"output", p.output}});
  manifest["processes"] = processes;
  std::ofstream(r.manifest_path) << manifest.dump(2) << "\n";
  return r;
}

}  // namespace zimp::sim
