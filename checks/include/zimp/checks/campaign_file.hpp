#pragma once
// A campaign file (YAML): a base scenario and a grid of overrides, expanded into one scenario
// per session. Schema in checks/README.md; errors name the file and field (zimp::ConfigError).
//
//   campaign:
//     name: damping
//     base_scenario: ../configs/scenarios/walk_2kg_cd.yaml   # relative to this file
//     set: {scenario.duration: 60}                           # fixed overrides (dotted keys)
//     axes:                                                  # the grid, first axis slowest
//       - {name: regime, key: scenario.regime, values: [ud, cd, od]}
//       - {name: terrain, key: scenario.terrain, values: [{type: flat}, {type: rough, seed: 3}], labels: [flat, rough]}
//     group_by: [regime, terrain]                            # default: every axis but `seed`
//     violin: {x: regime, panels: [terrain], y_range: [-0.3, 0.15]}  # optional margin violin figure
//     session_command: "{zimp} session --scenario {scenario} --out {out} --json"   # optional

#include <string>
#include <vector>

namespace zimp::checks {

// The key of an axis whose values are scenario files: each run starts from its own base (a task
// set: datasets/campaigns/lab.yaml), the other axes and `set:` vary what every one of them says.
inline constexpr const char* kBaseScenarioAxisKey = "base_scenario";

struct CampaignAxis {
  std::string name;
  std::string key;                  // dotted path in the scenario ("scenario.payload"), or kBaseScenarioAxisKey
  std::vector<std::string> values;  // YAML text of each value (flow style); resolved paths for a base_scenario axis
  std::vector<std::string> labels;  // short names for ids and tables (default: the values)
  std::vector<std::string> base_texts;  // a base_scenario axis: each value's text
};

struct CampaignFile {
  std::string name;
  std::string path;              // of the campaign file
  std::string base_scenario;     // resolved path (with a base_scenario axis: its first value)
  std::string base_text;         // its text
  std::vector<std::pair<std::string, std::string>> set;  // key, YAML value
  std::vector<CampaignAxis> axes;
  std::vector<std::string> group_by;  // axis names
  std::string violin_x;               // axis name, "" for no violin figure
  std::vector<std::string> violin_panels;
  // Margin axis of every panel, m. A fall's last ticks put the ZMP metres away (the normal force
  // goes to zero) and autoscaling would flatten every violin; ticks below are counted instead.
  double violin_y_min = -0.3, violin_y_max = 0.15;
  std::string session_command;        // with {zimp}, {scenario}, {out} placeholders
};

struct CampaignRun {
  std::string id;  // "regime-ud_terrain-flat": folder name, unique in the grid
  std::vector<std::string> labels;  // one per axis
  std::string scenario_yaml;        // the expanded scenario, paths made absolute
};

CampaignFile load_campaign(const std::string& path);
CampaignFile parse_campaign(const std::string& yaml_text, const std::string& source, const std::string& base_dir);

// Every grid point in order (first axis slowest). Throws ConfigError when a key cannot be set.
std::vector<CampaignRun> expand_campaign(const CampaignFile& campaign);

}  // namespace zimp::checks
