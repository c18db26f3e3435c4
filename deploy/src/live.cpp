// `zimp live`'s checks (live.hpp): none of them commands a motor or starts a node that could.
#include "zimp/deploy/live.hpp"

#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "zimp/common/error.hpp"
#include "zimp/common/json.hpp"
#include "zimp/common/process.hpp"
#include "zimp/controller/node_config.hpp"
#include "zimp/deploy/bridge.hpp"
#include "zimp/deploy/live_session.hpp"
#include "zimp/deploy/unitree_low_level.hpp"
#include "zimp/deploy/promotion.hpp"
#include "zimp/replay/session.hpp"

namespace zimp::deploy {
namespace fs = std::filesystem;

namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

LiveCheck check_controller_config(const std::string& config) {
  try {
    controller::load_controller_params(config);
    return {"controller_config", true, config + " loads and validates (with the robot and gait files it names)"};
  } catch (const std::exception& e) {
    return {"controller_config", false, e.what()};
  }
}

LiveCheck check_bridge_config(const std::string& path) {
  try {
    load_bridge_config(path);
    return {"bridge_config", true, path + " loads and validates (robot, estimator and supervisor configs)"};
  } catch (const std::exception& e) {
    return {"bridge_config", false, e.what()};
  }
}

// What a program prints on stdout for argv (none of them commands a motor); `why` when it failed.
struct Answer {
  bool ok = false;
  std::string out, why;
};
Answer ask(const std::string& name, const std::vector<std::string>& argv) {
  const CapturedRun run = run_captured(name, argv, 20.0);
  return {run.status.ok(), run.out, run.status.ok() ? "" : run.status.describe() + ": " + run.last_error_line};
}

// The Unitree link: the bridge that would run was built with the SDK, the link's config
// validates, the scenario describes the session (zimp-sim --describe: its configs, load and
// duration; no plant is stepped), and the controller needs no ARM_STATE (the robot's bus has no
// arm encoders: no observer, no ARMPC). Nothing is sent to the robot (the legacy SDK has no query
// without a command).
LiveCheck check_unitree_link(const LiveOptions& o) {
  const auto fail = [](const std::string& why) { return LiveCheck{"robot_link", false, "--link unitree: " + why}; };
  const std::string bridge = bridge_binary();
  try {
    const controller::ControllerParams p = controller::load_controller_params(o.config);
    if (p.mpc.model != controller::MpcModel::Srbd || p.wrench_source == controller::WrenchSource::Observer) {
      return fail(o.config + " needs ARM_STATE (the ARMPC or wrench_source observer), which the robot's bus does not have "
                  "(deploy/README.md \"The Unitree link\"): use the nominal on static_arm");
    }
    replay::describe_scenario(replay::sim_binary(), o.scenario);
    load_unitree_link_config(o.unitree_config);
    const std::optional<std::string> found = find_program(bridge);
    if (!found) return fail("zimp-bridge not found ('" + bridge + "': set ZIMP_BRIDGE_BIN or put it on PATH)");
    const Answer a = ask("zimp-bridge", {*found, "--describe-links"});
    if (!a.ok) return fail(*found + " --describe-links " + a.why);
    if (!parse_json(a.out, "zimp-bridge --describe-links").value("unitree_sdk", false)) {
      return fail(*found + " has no Unitree link (a build without the SDK: configure with -DZIMP_UNITREE_SDK_DIR=..., "
                  "deploy/README.md \"The Unitree link\")");
    }
    return {"robot_link", true, "--link unitree: " + *found + " has the Unitree link; " + o.unitree_config + " validates"};
  } catch (const std::exception& e) {
    return fail(e.what());
  }
}

// The sim link: zimp-sim found and describing the scenario it would run (no plant is stepped).
LiveCheck check_link(const LiveOptions& o) {
  if (o.link == "unitree") return check_unitree_link(o);
  const std::string sim = replay::sim_binary();
  const std::optional<std::string> found = find_program(sim);
  if (!found) return {"robot_link", false, "--link sim: zimp-sim not found ('" + sim + "': set ZIMP_SIM_BIN or put it on PATH)"};
  try {
    const Answer a = ask("zimp-sim", {*found, "--config", o.scenario, "--describe"});
    if (!a.ok) return {"robot_link", false, "--link sim: zimp-sim --describe " + o.scenario + " " + a.why};
    const nlohmann::json doc = parse_json(a.out, "zimp-sim --describe");
    return {"robot_link", true,
            "--link sim: " + *found + " runs " + o.scenario + " (scenario " + doc.value("name", "?") + ", in realtime under the bridge)"};
  } catch (const std::exception& e) {
    return {"robot_link", false, std::string("--link sim: ") + e.what()};
  }
}

// The monotonic clock the bridge's loop runs on: its resolution and 100 ticks of the 2 ms
// period (absolute sleeps, as the loop does), and whether SCHED_FIFO and mlockall are permitted
// (without them the bridge warns and runs anyway: reported, not a failure).
LiveCheck check_clock() {
  timespec res{};
  if (clock_getres(CLOCK_MONOTONIC, &res) != 0) return {"clock", false, "CLOCK_MONOTONIC: not available"};
  const double res_s = static_cast<double>(res.tv_sec) + 1e-9 * static_cast<double>(res.tv_nsec);
  if (res_s > 1e-6) return {"clock", false, "CLOCK_MONOTONIC: resolution " + fixed(res_s * 1e6, 1) + " us (the 2 ms loop needs 1 us or better)"};
  auto now = [] {
    timespec t{};
    clock_gettime(CLOCK_MONOTONIC, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  constexpr int kTicks = 100;
  constexpr double kPeriod = 0.002;
  std::vector<double> late;
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  const double start = now();
  for (int i = 1; i <= kTicks; ++i) {
    next.tv_nsec += 2'000'000;
    if (next.tv_nsec >= 1'000'000'000) {
      next.tv_nsec -= 1'000'000'000;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    late.push_back(now() - (start + i * kPeriod));
  }
  if (!(now() > start)) return {"clock", false, "CLOCK_MONOTONIC does not advance"};
  std::sort(late.begin(), late.end());
  const double p50 = late[kTicks / 2], p99 = late[kTicks * 99 / 100];
  rlimit rt{}, mem{};
  getrlimit(RLIMIT_RTPRIO, &rt);
  getrlimit(RLIMIT_MEMLOCK, &mem);
  const bool root = ::geteuid() == 0;
  const bool fifo = root || rt.rlim_cur > 0;
  const bool lock = root || mem.rlim_cur == RLIM_INFINITY;
  return {"clock", true,
          "CLOCK_MONOTONIC, resolution " + fixed(res_s * 1e9, 0) + " ns; " + std::to_string(kTicks) + " ticks of 2 ms: wake-up late p50 " +
              fixed(p50 * 1e6, 0) + " us, p99 " + fixed(p99 * 1e6, 0) + " us; SCHED_FIFO " + (fifo ? "permitted" : "not permitted") +
              ", mlockall " + (lock ? "permitted" : "limited") + (fifo && lock ? "" : " (the bridge warns and runs without)")};
}

}  // namespace

bool LiveReport::ok() const {
  return !checks.empty() && std::all_of(checks.begin(), checks.end(), [](const LiveCheck& c) { return c.ok; });
}

nlohmann::json LiveReport::to_json() const {
  nlohmann::json list = nlohmann::json::array();
  for (const LiveCheck& c : checks) list.push_back({{"name", c.name}, {"ok", c.ok}, {"detail", c.detail}});
  nlohmann::json j = {{"ok", ok()}, {"checks", list}};
  if (!promoted) j["promote_command"] = promote_command;
  return j;
}

LiveReport run_live_checks(const LiveOptions& o) {
  LiveReport r;
  const PromotionSubject subject = hash_subject(o.controller, o.config);
  const RecordMatch m = match_record(o.records_dir, subject);
  r.promoted = m.status == MatchStatus::Passed;
  r.promote_command = promote_command(subject.binary.path, subject.config.path, o.records_dir);
  r.checks.push_back({"promotion", r.promoted,
                      r.promoted ? "controller " + subject.binary.path + " (sha256 " + subject.binary.sha256.substr(0, 12) + ") with " +
                                       subject.config.path + ": " + m.reason
                                 : m.reason});
  r.checks.push_back(check_controller_config(subject.config.path));
  r.checks.push_back(check_bridge_config(o.bridge_config));
  r.checks.push_back(check_link(o));
  r.checks.push_back(check_clock());
  return r;
}

}  // namespace zimp::deploy
