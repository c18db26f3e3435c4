// zimp campaign FILE [--backend local|slurm] [--jobs N] [--out DIR] [--session-command CMD] [--list] [--json]
// (`campaign task` and `campaign collect`, the Slurm side, are in verb_campaign_slurm.cpp.)
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <thread>
#include <unistd.h>

#include "verbs_internal.hpp"
#include "zimp/checks/campaign.hpp"
#include "zimp/checks/campaign_slurm.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"

namespace zimp::checks {
namespace {

struct CampaignVerbOptions {
  std::string file;
  std::string backend = "local";
  int jobs = 0;
  std::string out_dir;
  std::string session_command;
  std::string partition;
  std::vector<std::string> sbatch_args;
  bool list = false;
  bool recheck = false;
  bool json = false;
};

int submit_to_slurm(const CampaignFile& campaign, const std::vector<CampaignRun>& runs, const std::string& out,
                    const CampaignVerbOptions& o) {
  SlurmSubmitOptions so;
  so.out_dir = std::filesystem::absolute(out).lexically_normal().string();
  so.zimp_path = self_path();
  so.partition = o.partition;
  so.max_running = o.jobs;
  so.sbatch_args = o.sbatch_args;
  const SlurmSubmission s = submit_campaign_array(campaign, runs, so);
  const std::string collect = "zimp campaign collect " + out + " --wait";
  if (o.json) {
    print_json({{"backend", "slurm"},
                     {"job_id", s.job_id.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.job_id)},
                     {"array", s.array},
                     {"submitted", s.indices.size()},
                     {"finished", s.finished},
                     {"queued", s.queued},
                     {"sessions", runs.size()},
                     {"out", out},
                     {"collect", collect}});
  } else if (s.job_id.empty()) {
    std::cout << "nothing to submit: " << s.finished << " of " << runs.size() << " sessions have a result, " << s.queued
              << " are still queued or running\ncollect: " << collect << "\n";
  } else {
    std::cout << "submitted Slurm job " << s.job_id << ": " << s.indices.size() << " of " << runs.size() << " sessions (array "
              << s.array << "), " << s.finished << " already done, " << s.queued << " still queued\n"
              << "task output: " << so.out_dir << "/slurm/" << s.job_id << "_INDEX.out\ncollect: " << collect << "\n";
  }
  return kExitOk;
}

int run_campaign_verb(const CampaignVerbOptions& o) {
  if (o.file.empty()) throw InputError("zimp campaign: a campaign FILE is required (or `zimp campaign collect DIR`)");
  const CampaignFile campaign = load_campaign(o.file);
  const std::vector<CampaignRun> runs = expand_campaign(campaign);
  const std::string out = o.out_dir.empty() ? "out/campaigns/" + campaign.name : o.out_dir;
  if (o.list) {
    nlohmann::json ids = nlohmann::json::array();
    for (const CampaignRun& r : runs) ids.push_back(r.id);
    if (o.json) {
      print_json({{"campaign", campaign.name}, {"out", out}, {"runs", ids}});
    } else {
      for (const CampaignRun& r : runs) std::cout << r.id << "\n";
    }
    return kExitOk;
  }
  write_campaign_record(out, o.file, o.session_command);
  if (o.backend == "slurm") return submit_to_slurm(campaign, runs, out, o);
  CampaignOptions co;
  co.out_dir = out;
  co.jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  co.zimp_path = self_path();
  co.session_command = o.session_command;
  co.recheck = o.recheck;
  return report_campaign(campaign, run_campaign(campaign, runs, co), out, o.json);
}

}  // namespace

std::string self_path() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("zimp") : p.string();
}

int report_campaign(const CampaignFile& campaign, const std::vector<RunOutcome>& outcomes, const std::string& out, bool json) {
  nlohmann::json doc = write_campaign_aggregates(campaign, outcomes, out);
  doc["out"] = out;
  nlohmann::json failures = nlohmann::json::array(), missing = nlohmann::json::array();
  for (const RunOutcome& r : outcomes) {
    if (r.missing) {
      missing.push_back({{"run", r.run.id}, {"error", r.error}});
    } else if (!r.checked) {
      failures.push_back({{"run", r.run.id}, {"error", r.error}});
    }
  }
  doc["failures"] = failures;
  doc["missing"] = missing;
  if (json) {
    print_json(doc);
  } else {
    std::cout << read_text_file(out + "/aggregate.md");
    for (const auto& f : failures) std::cout << "failed: " << f["run"].get<std::string>() << ": " << f["error"].get<std::string>() << "\n";
    for (const auto& f : missing) std::cout << "missing: " << f["run"].get<std::string>() << ": " << f["error"].get<std::string>() << "\n";
    std::cout << "tables: " << out << "/aggregate.{md,csv,json}" << (doc.contains("violin") ? ", figure: " + out + "/violin.png" : "")
              << "\n";
  }
  return failures.empty() && missing.empty() ? kExitOk : kExitFailed;
}

void register_campaign(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<CampaignVerbOptions>();
  CLI::App* sub = app.add_subcommand("campaign", "run a grid of scenarios as sessions in parallel, check each, aggregate (resumable)");
  sub->add_option("file", o->file, "campaign YAML (datasets/campaigns/)");
  sub->add_option("--backend", o->backend, "local: sessions on this machine; slurm: one Slurm job array, then `campaign collect`")
      ->check(CLI::IsMember({"local", "slurm"}));
  sub->add_option("--jobs,-j", o->jobs, "sessions at once (local: default the number of cores; slurm: array tasks at once, default no limit)")->check(CLI::PositiveNumber);
  sub->add_option("--out", o->out_dir, "output folder (default out/campaigns/NAME); an existing one is resumed");
  sub->add_option("--session-command", o->session_command,
                  "command per session with {zimp} {scenario} {out} (default: the file's, else `zimp session`)");
  sub->add_option("--partition", o->partition, "slurm: the partition (default: the cluster's)");
  sub->add_option("--sbatch-arg", o->sbatch_args, "slurm: one more sbatch argument, repeatable (--sbatch-arg=--time=30)")
      ->allow_extra_args(false);
  sub->add_flag("--recheck", o->recheck, "check the kept session logs again (sessions with a log are not re-run)");
  sub->add_flag("--list", o->list, "print the run ids of the grid and stop");
  sub->add_flag("--json", o->json, "print one JSON document (the aggregate; with slurm, the submission)");
  register_campaign_slurm(*sub, exit_code);
  sub->callback([o, sub, &exit_code] {
    if (!sub->get_subcommands().empty()) return;  // `campaign task` / `campaign collect` ran
    exit_code = run_campaign_verb(*o);
  });
}

}  // namespace zimp::checks
