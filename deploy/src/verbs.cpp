// `zimp promote` and `zimp live`: options and printing only; the work is promote.cpp and live.cpp.
#include "zimp/deploy/verbs.hpp"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>

#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"
#include "zimp/deploy/live.hpp"
#include "zimp/deploy/live_session.hpp"
#include "zimp/deploy/promote.hpp"
#include "zimp/replay/session.hpp"

namespace zimp::deploy {
namespace {
namespace fs = std::filesystem;

std::string datasets_dir() { return fs::path(default_config_dir()).parent_path().string(); }

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("zimp") : p.string();
}

struct PromoteVerb {
  PromoteOptions o;
  bool json = false;
};

int run_promote_verb(PromoteVerb v) {
  if (v.o.records_dir.empty()) v.o.records_dir = default_records_dir();
  v.o.datasets_dir = datasets_dir();  // the default suite's (default_golden_suite), when --suite is not given
  if (v.o.campaign.empty()) v.o.campaign = datasets_dir() + "/campaigns/promotion.yaml";
  v.o.zimp = self_exe();
  const PromotionRecord rec = run_promote(v.o);
  if (v.json) {
    nlohmann::json doc = rec.to_json();
    doc["record"] = record_path(v.o.records_dir, rec.subject);
    print_json(doc);
  } else {
    for (const Verdict& vd : rec.verdicts) std::cout << (vd.pass ? "PASS  " : "FAIL  ") << vd.name << ": " << vd.detail << "\n";
    std::cout << (rec.passed ? "promoted: " : "not promoted: ") << rec.subject.binary.path << " with " << rec.subject.config.path
              << "\nrecord: " << record_path(v.o.records_dir, rec.subject) << "\n";
  }
  return rec.passed ? kExitOk : kExitFailed;
}

struct LiveVerb {
  LiveOptions o;
  bool dry_run = false, json = false;
  std::string out_dir;
};

int run_live_verb(LiveVerb v) {
  const std::string configs = default_config_dir();
  if (v.o.controller.empty()) v.o.controller = replay::controller_binary();
  if (v.o.config.empty()) v.o.config = configs + "/controller_live.yaml";
  if (v.o.records_dir.empty()) v.o.records_dir = default_records_dir();
  if (v.o.bridge_config.empty()) v.o.bridge_config = configs + "/bridge.yaml";
  if (v.o.scenario.empty()) v.o.scenario = configs + "/scenarios/walk_realtime_2p5kg_cd.yaml";
  if (v.o.unitree_config.empty()) v.o.unitree_config = configs + "/unitree_link.yaml";
  const LiveReport r = run_live_checks(v.o);
  if (v.json && v.dry_run) {
    nlohmann::json doc = r.to_json();
    doc["dry_run"] = true;
    print_json(doc);
  } else {
    for (const LiveCheck& c : r.checks) (v.json ? std::cerr : std::cout) << (c.ok ? "ok    " : "FAIL  ") << c.name << ": " << c.detail << "\n";
  }
  if (!r.promoted) {
    std::cerr << "zimp live: refused: " << r.checks.front().detail << "; run: " << r.promote_command << "\n";
    return kExitFailed;
  }
  if (!r.ok()) {
    std::string failed;
    for (const LiveCheck& c : r.checks) {
      if (!c.ok) failed += (failed.empty() ? "" : ", ") + c.name;
    }
    std::cerr << "zimp live: refused: " << failed << " failed (above)\n";
    return kExitFailed;
  }
  if (v.dry_run) {
    std::cerr << "zimp live --dry-run: every check passed; no node was started, no motor commanded\n";
    return kExitOk;
  }
  LiveSessionOptions s;
  s.checked = v.o;
  s.out_dir = v.out_dir;
  const LiveSessionResult res = run_live_session(s);
  if (v.json) print_json(res.to_json());
  return res.failure.empty() ? kExitOk : kExitFailed;
}

void register_promote(CLI::App& app, int& exit_code) {
  auto v = std::make_shared<PromoteVerb>();
  CLI::App* sub = app.add_subcommand(
      "promote", "the promotion gate: the golden replay suite and a check campaign through one controller build and config; writes "
                 "the promotion record `zimp live` requires (exit 0 passed, 1 a check failed, 2 bad input)");
  sub->add_option("--controller", v->o.controller, "the zimp-controller binary to promote")->required();
  sub->add_option("--config", v->o.config, "its controller config (YAML)")->required();
  sub->add_option("--records", v->o.records_dir, "folder of promotion records (default $XDG_DATA_HOME/zimp/promotions or "
                                                 "~/.local/share/zimp/promotions)");
  sub->add_option("--suite", v->o.suite,
                  "golden sessions to replay (default datasets/sessions, datasets/sessions_live for a config with "
                  "mpc.apply_after_ticks > 0)");
  sub->add_option("--campaign", v->o.campaign, "check campaign (default datasets/campaigns/promotion.yaml)");
  sub->add_option("--work", v->o.work_dir, "folder for the run's outputs (a fresh zimp-promote-* inside it; default $TMPDIR)");
  sub->add_option("--jobs", v->o.jobs, "campaign sessions at once")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_flag("--json", v->json, "print the record as one JSON document");
  sub->callback([v, &exit_code] { exit_code = run_promote_verb(*v); });
}

void register_live(CLI::App& app, int& exit_code) {
  auto v = std::make_shared<LiveVerb>();
  CLI::App* sub = app.add_subcommand(
      "live", "live control through zimp-bridge, only for a promoted controller build and config; --dry-run makes every check "
              "(promotion record, configs, robot link, clock) without commanding a motor");
  sub->add_option("--controller", v->o.controller, "zimp-controller binary (default: ZIMP_CONTROLLER_BIN, the build tree's, PATH)");
  sub->add_option("--config", v->o.config,
                  "controller config (default datasets/configs/controller_live.yaml: the MPC beside the ticks)");
  sub->add_option("--records", v->o.records_dir, "folder of promotion records (as zimp promote)");
  sub->add_option("--bridge-config", v->o.bridge_config, "zimp-bridge's config (default datasets/configs/bridge.yaml)");
  sub->add_option("--scenario", v->o.scenario,
                  "the session: its configs, payload, regime and duration; on the sim link also the plant zimp-sim runs "
                  "(default datasets/configs/scenarios/walk_realtime_2p5kg_cd.yaml)");
  sub->add_option("--link", v->o.link, "robot link: sim (zimp-sim in realtime) or unitree (the Aliengo; a zimp-bridge "
                                       "built with the Unitree SDK)")
      ->check(CLI::IsMember({"sim", "unitree"}))
      ->capture_default_str();
  sub->add_option("--unitree-config", v->o.unitree_config,
                  "--link unitree: the link's config (default datasets/configs/unitree_link.yaml)");
  sub->add_option("--out", v->out_dir, "the live session's folder (log, manifest, each node's output)");
  sub->add_flag("--dry-run", v->dry_run, "make every check, start nothing, command no motor");
  sub->add_flag("--json", v->json, "print one JSON document (the checks; the session's record without --dry-run)");
  sub->callback([v, &exit_code] { exit_code = run_live_verb(*v); });
}

}  // namespace

void register_operator(CLI::App& app, int& exit_code);  // operator_verb.cpp

void register_verbs(CLI::App& app, int& exit_code) {
  register_promote(app, exit_code);
  register_live(app, exit_code);
  register_operator(app, exit_code);
}

}  // namespace zimp::deploy
