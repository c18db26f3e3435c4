// zimp check LOG [--scenario FILE] [--payload KG] [--report DIR] [--json]
#include <CLI/CLI.hpp>
#include <iostream>

#include "verbs_internal.hpp"
#include "zimp/checks/log_check.hpp"
#include "zimp/checks/report.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"

namespace zimp::checks {
namespace {

struct CheckOptions {
  std::string log;
  std::string scenario;
  double payload = -1.0;
  std::string report_dir;
  bool json = false;
};

int run_check(const CheckOptions& o) {
  LogCheckOptions lo;
  lo.log_path = o.log;
  if (!o.scenario.empty()) lo.scenario_path = o.scenario;
  if (o.payload >= 0) lo.payload_kg = o.payload;
  lo.config_dir = default_config_dir();
  lo.record_series = !o.report_dir.empty();
  const LogCheckResult r = check_log(lo);
  nlohmann::json doc = to_json(r.verdict);
  doc["log"] = o.log;
  doc["session"] = {{"id", r.session.session_id}, {"scenario", r.session.scenario}, {"source", r.session.source}};
  doc["log_stats"] = {{"bytes", r.stats.bytes}, {"events", r.stats.events}, {"damaged_bytes", r.stats.damaged_bytes}};
  if (!o.report_dir.empty()) doc["report"] = write_report(r, o.log, o.report_dir);
  if (o.json) {
    print_json(doc);
  } else {
    std::cout << to_text(r.verdict);
    if (!o.report_dir.empty()) std::cout << "report: " << doc["report"].get<std::string>() << "\n";
  }
  return r.verdict.pass ? kExitOk : kExitFailed;
}

}  // namespace

void register_check(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* sub = app.add_subcommand("check", "ZMP-stability invariants over a session log: verdict, exit 1 if any fails");
  sub->add_option("log", o->log, "session log (.lcmlog)")->required();
  sub->add_option("--scenario", o->scenario, "scenario YAML whose `checks:` section sets the thresholds (default: the log's own)");
  sub->add_option("--payload", o->payload, "payload kg for the kinematic CoM of hardware logs (default: the scenario's)");
  sub->add_option("--report", o->report_dir, "write an HTML report with figures into this folder");
  sub->add_flag("--json", o->json, "print one JSON document");
  sub->callback([o, &exit_code] { exit_code = run_check(*o); });
}

}  // namespace zimp::checks
