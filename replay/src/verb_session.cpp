// zimp session --scenario FILE --out DIR [--lcm-url URL] [--stall-timeout S] [--json]
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "zimp/common/error.hpp"
#include "zimp/common/json.hpp"
#include "zimp/replay/session.hpp"
#include "zimp/replay/verbs.hpp"

namespace zimp::replay {
namespace {

struct SessionVerbOptions {
  SessionOptions session;
  std::string execution = "auto";
  bool json = false;
};

int run_session_verb(SessionVerbOptions opt) {
  opt.session.execution = opt.execution == "processes"    ? Execution::Processes
                          : opt.execution == "in-process" ? Execution::InProcess
                                                          : Execution::Auto;
  const SessionResult r = run_session(opt.session);
  if (opt.json) {
    nlohmann::json doc = {{"log", r.log_path},
                          {"manifest", r.manifest_path},
                          {"fell", r.fell},
                          {"sim_time_s", r.sim_time_s},
                          {"wall_time_s", r.wall_time_s},
                          {"mean_forward_speed_mps", r.mean_forward_speed_mps},
                          {"lcm_url", r.lcm_url},
                          {"controller", r.controller},
                          {"observer", r.observer},
                          {"execution", r.execution},
                          {"real_time_factor", r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0},
                          {"recorder", r.recorder},
                          {"commands_rejected", r.commands_rejected},
                          {"recorder_drops", r.recorder_drops},
                          {"recorder_gaps", r.recorder_gaps}};
    if (!r.failure.empty()) doc["failure"] = r.failure;
    print_json(doc);
  } else {
    std::cout << "session: " << r.sim_time_s << " s of sim in " << r.wall_time_s << " s" << (r.fell ? ", FELL" : "")
              << ", mean forward speed " << r.mean_forward_speed_mps << " m/s\n  log " << r.log_path << "\n  manifest "
              << r.manifest_path << "\n";
  }
  if (!r.failure.empty()) {
    std::cerr << "zimp session: failed: " << r.failure << "\n  the log up to then: " << r.log_path << "\n";
    return kExitFailed;
  }
  return kExitOk;
}

}  // namespace

void register_verbs(CLI::App& app, int& exit_code, InProcessRunner in_process) {
  auto opt = std::make_shared<SessionVerbOptions>();
  opt->session.in_process = in_process;
  CLI::App* sub = app.add_subcommand(
      "session", "Run one scenario: zimp-controller, zimp-observer (when the scenario names its config) and zimp-sim on a private LCM "
      "URL with the recorder; one log and its manifest");
  sub->add_option("--scenario", opt->session.scenario_path, "scenario YAML (datasets/configs/scenarios/)")->required();
  sub->add_option("--out", opt->session.out_dir, "folder for session.lcmlog, its manifest, session.json, terrain.bt")->required();
  sub->add_option("--lcm-url", opt->session.lcm_url, "LCM URL (default: a private udpm URL for this session)");
  sub->add_option("--stall-timeout", opt->session.stall_timeout_s, "wall seconds a node may stay silent before it counts as hung")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--execution", opt->execution,
                  "auto (in-process for lockstep scenarios), processes (the node binaries over the bus) or in-process")
      ->check(CLI::IsMember({"auto", "processes", "in-process"}))
      ->capture_default_str();
  sub->add_flag("--json", opt->json, "print one JSON document");
  sub->callback([opt, &exit_code] { exit_code = run_session_verb(*opt); });
  register_replay_verb(app, exit_code, std::move(in_process));
}

}  // namespace zimp::replay
