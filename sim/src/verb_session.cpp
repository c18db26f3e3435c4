// zimp session --scenario FILE --out DIR [--lcm-url URL] [--json]
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "zimp/core/config.hpp"
#include "zimp/sim/session.hpp"
#include "zimp/sim/verbs.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/json.hpp"

namespace zimp::sim {
namespace {

struct SessionVerbOptions {
  SessionOptions session;
  bool json = false;
};

int run_session_verb(const SessionVerbOptions& opt) {
  SessionResult r;
  try {
    r = run_session(opt.session);
  } catch (const ConfigError& e) {
    throw InputError(e.what());
  } catch (const std::exception& e) {
    std::cerr << "zimp session: " << e.what() << "\n";
    return kExitFailed;
  }
  if (opt.json) {
    print_json({{"log", r.log_path},
                     {"manifest", r.manifest_path},
                     {"fell", r.fell},
                     {"sim_time_s", r.sim_time_s},
                     {"wall_time_s", r.wall_time_s},
                     {"mean_forward_speed_mps", r.mean_forward_speed_mps},
                     {"lcm_url", r.lcm_url},
                     {"controller", r.controller},
                     {"recorder", r.recorder},
                     {"commands_rejected", r.commands_rejected},
                     {"recorder_drops", r.recorder_drops},
                     {"recorder_gaps", r.recorder_gaps}});
  } else {
    std::cout << "session: " << r.sim_time_s << " s of sim in " << r.wall_time_s << " s" << (r.fell ? ", FELL" : "")
              << ", mean forward speed " << r.mean_forward_speed_mps << " m/s\n  log " << r.log_path << "\n  manifest "
              << r.manifest_path << "\n";
  }
  return kExitOk;
}

}  // namespace

void register_verbs(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<SessionVerbOptions>();
  CLI::App* sub = app.add_subcommand(
      "session", "Run one scenario: recorder, zimp-controller and zimp-sim on a private LCM URL; one log and its manifest");
  sub->add_option("--scenario", opt->session.scenario_path, "scenario YAML (datasets/configs/scenarios/)")->required();
  sub->add_option("--out", opt->session.out_dir, "folder for session.lcmlog, manifest.json, terrain.bt")->required();
  sub->add_option("--lcm-url", opt->session.lcm_url, "LCM URL (default: a private udpm URL for this session)");
  sub->add_flag("--json", opt->json, "print one JSON document");
  sub->callback([opt, &exit_code] { exit_code = run_session_verb(*opt); });
}

}  // namespace zimp::sim
