#pragma once
// Internal: each verb of checks/ registers itself.
#include <string>
#include <vector>

#include "zimp/checks/campaign.hpp"

namespace zimp::checks {
void register_check(CLI::App& app, int& exit_code);
void register_campaign(CLI::App& app, int& exit_code);
void register_campaign_slurm(CLI::App& campaign, int& exit_code);  // `campaign task`, `campaign collect`
void register_catalog(CLI::App& app, int& exit_code);
void register_analyze_fft(CLI::App& analyze, int& exit_code);
void register_analyze_identify(CLI::App& analyze, int& exit_code);

// The running zimp binary (what sessions and Slurm tasks run).
std::string self_path();
// Writes the aggregates of `outcomes` and prints them (or one JSON document), naming every failed
// and missing session: exit 0 when all were checked, 1 otherwise. Both backends end here.
int report_campaign(const CampaignFile& campaign, const std::vector<RunOutcome>& outcomes, const std::string& out, bool json);
}  // namespace zimp::checks
