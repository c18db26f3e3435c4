#pragma once
// `zimp campaign`: runs every session of a campaign grid as a process (`zimp session` or the
// file's session_command), checks each log, keeps everything under OUT/runs/<id>/, and writes
// the aggregates. Resumable: a run whose verdict.json exists is not run again.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "zimp/checks/campaign_file.hpp"

namespace zimp::checks {

struct CampaignOptions {
  std::string out_dir;
  int jobs = 1;
  std::string zimp_path;        // replaces {zimp} in the session command
  std::string session_command;  // overrides the campaign file's when not empty
  bool progress = true;         // progress bar on stderr
  bool recheck = false;         // check the kept logs again (a newer checker) instead of reusing verdicts
};

struct RunOutcome {
  CampaignRun run;
  bool reused = false;       // verdict.json was already there
  bool checked = false;      // a verdict exists
  bool missing = false;      // neither a verdict nor a failure (not run yet, running, or killed)
  std::string error;         // why the session or its check failed
  nlohmann::json verdict;    // the check's JSON (with "run" and "labels")
  std::vector<double> margins;  // per state tick, for the distribution figures
};

// Runs (or reuses) every run in `runs`; never throws for a failing session (its error is kept).
std::vector<RunOutcome> run_campaign(const CampaignFile& campaign, const std::vector<CampaignRun>& runs,
                                     const CampaignOptions& options);

// One session of the grid, exactly as run_campaign runs it (a Slurm array task calls this):
// reuses OUT/runs/ID/verdict.json when there, else runs, logs and checks it.
RunOutcome run_campaign_session(const CampaignFile& campaign, const CampaignRun& run, const CampaignOptions& options);

// What OUT/runs/ID/ holds for a run, without running anything: a verdict (checked), a
// failed.json (error), or neither (missing).
RunOutcome load_run_outcome(const CampaignRun& run, const std::string& out_dir);

// A campaign's folder names what it runs: OUT/campaign.yaml (the file's text as submitted) and
// OUT/campaign.json (where the file was, for its relative paths, and the session command), so
// `campaign task` and `campaign collect` expand the same grid from OUT alone.
struct CampaignRecord {
  CampaignFile campaign;
  std::string session_command;  // the --session-command override ("" for the file's)
};
void write_campaign_record(const std::string& out_dir, const std::string& campaign_path, const std::string& session_command);
// InputError naming OUT when it is not a campaign folder.
CampaignRecord read_campaign_record(const std::string& out_dir);

// Aggregates per group_by cell: OUT/aggregate.md, .csv, .json; OUT/violin.png when the file asks.
// Returns the JSON written.
nlohmann::json write_campaign_aggregates(const CampaignFile& campaign, const std::vector<RunOutcome>& outcomes,
                                         const std::string& out_dir);

}  // namespace zimp::checks
