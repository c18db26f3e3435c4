// zimp campaign FILE [--jobs N] [--out DIR] [--session-command CMD] [--list] [--json]
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <thread>
#include <unistd.h>

#include "verbs_internal.hpp"
#include "zimp/checks/campaign.hpp"

namespace zimp::checks {
namespace {

struct CampaignVerbOptions {
  std::string file;
  int jobs = 0;
  std::string out_dir;
  std::string session_command;
  bool list = false;
  bool recheck = false;
  bool json = false;
};

std::string self_path() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("zimp") : p.string();
}

int run_campaign_verb(const CampaignVerbOptions& o) {
  const CampaignFile campaign = load_campaign(o.file);
  const std::vector<CampaignRun> runs = expand_campaign(campaign);
  const std::string out = o.out_dir.empty() ? "out/campaigns/" + campaign.name : o.out_dir;
  if (o.list) {
    nlohmann::json ids = nlohmann::json::array();
    for (const CampaignRun& r : runs) ids.push_back(r.id);
    if (o.json) {
      cli::print_json({{"campaign", campaign.name}, {"out", out}, {"runs", ids}});
    } else {
      for (const CampaignRun& r : runs) std::cout << r.id << "\n";
    }
    return cli::kExitOk;
  }
  CampaignOptions co;
  co.out_dir = out;
  co.jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  co.zimp_path = self_path();
  co.session_command = o.session_command;
  co.recheck = o.recheck;
  cli::make_directories(out);
  cli::write_text_file(out + "/campaign.yaml", cli::read_text_file(o.file));
  const std::vector<RunOutcome> outcomes = run_campaign(campaign, runs, co);
  nlohmann::json doc = write_campaign_aggregates(campaign, outcomes, out);
  doc["out"] = out;
  nlohmann::json failures = nlohmann::json::array();
  for (const RunOutcome& r : outcomes) {
    if (!r.checked) failures.push_back({{"run", r.run.id}, {"error", r.error}});
  }
  doc["failures"] = failures;
  if (o.json) {
    cli::print_json(doc);
  } else {
    std::cout << cli::read_text_file(out + "/aggregate.md");
    for (const auto& f : failures) std::cout << "failed: " << f["run"].get<std::string>() << ": " << f["error"].get<std::string>() << "\n";
    std::cout << "tables: " << out << "/aggregate.{md,csv,json}" << (doc.contains("violin") ? ", figure: " + out + "/violin.png" : "")
              << "\n";
  }
  return failures.empty() ? cli::kExitOk : cli::kExitCheckFailed;
}

}  // namespace

void register_campaign(CLI::App& app, cli::VerbResult& result) {
  auto o = std::make_shared<CampaignVerbOptions>();
  CLI::App* sub = app.add_subcommand("campaign", "run a grid of scenarios as sessions in parallel, check each, aggregate (resumable)");
  sub->add_option("file", o->file, "campaign YAML (datasets/campaigns/)")->required();
  sub->add_option("--jobs,-j", o->jobs, "sessions at once (default: the number of cores)")->check(CLI::PositiveNumber);
  sub->add_option("--out", o->out_dir, "output folder (default out/campaigns/NAME); an existing one is resumed");
  sub->add_option("--session-command", o->session_command,
                  "command per session with {zimp} {scenario} {out} (default: the file's, else `zimp session`)");
  sub->add_flag("--recheck", o->recheck, "check the kept session logs again (sessions with a log are not re-run)");
  sub->add_flag("--list", o->list, "print the run ids of the grid and stop");
  sub->add_flag("--json", o->json, "print one JSON document (the aggregate)");
  sub->callback([o, &result] { result.code = run_campaign_verb(*o); });
}

}  // namespace zimp::checks
