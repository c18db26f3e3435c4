#include "zimp/checks/scenario_params.hpp"

#include <filesystem>

#include "zimp/common/files.hpp"
#include "zimp/core/config.hpp"

namespace zimp::checks {
namespace {

// True when the YAML text parses and has this top-level mapping key (and sub-key, if given).
bool has_key(const std::string& text, const std::string& key, const std::string& sub = "") {
  try {
    const ConfigReader r(text, "");
    if (!r.has(key)) return false;
    return sub.empty() || r.child(key).has(sub);
  } catch (const std::exception&) {
    return false;
  }
}

std::string stem(const std::string& name) { return std::filesystem::path(name).stem().string(); }

}  // namespace

double scenario_payload_kg(const std::string& yaml_text, const std::string& source) {
  const ConfigReader root(yaml_text, source);
  // sim/'s schema nests everything under `scenario:` (sim/README.md); flat files are accepted too.
  if (root.has("scenario") && root.child("scenario").has("payload")) return root.child("scenario").non_negative("payload");
  const ConfigReader& r = root;
  if (r.has("payload_kg")) return r.non_negative("payload_kg");
  if (!r.has("payload")) return 0.0;
  if (has_key(yaml_text, "payload", "mass_kg")) return r.child("payload").non_negative("mass_kg");
  if (has_key(yaml_text, "payload", "mass")) return r.child("payload").non_negative("mass");
  return r.non_negative("payload");
}

SessionParams resolve_session_params(const std::vector<ConfigFile>& session_configs, const std::string& scenario_name,
                                     const std::optional<std::string>& scenario_path, const std::string& config_dir) {
  SessionParams p;
  const ConfigFile* robot = nullptr;
  const ConfigFile* arm = nullptr;
  const ConfigFile* scenario = nullptr;
  for (const ConfigFile& c : session_configs) {
    if (!robot && has_key(c.text, "robot", "trunk")) robot = &c;
    if (!arm && has_key(c.text, "arm", "mount")) arm = &c;
    const bool named = !scenario_name.empty() && (c.name == scenario_name || stem(c.name) == stem(scenario_name));
    if (!scenario && (named || has_key(c.text, "checks") || has_key(c.text, "scenario", "payload"))) scenario = &c;
  }
  p.robot = robot ? parse_robot_config(robot->text, "ZIMP_SESSION: configs[" + robot->name + "]")
                  : load_robot_config(config_dir + "/aliengo.yaml");
  p.arm = arm ? parse_arm_config(arm->text, "ZIMP_SESSION: configs[" + arm->name + "]")
              : load_arm_config(config_dir + "/arm.yaml");

  std::string text, source;
  if (scenario_path) {
    text = read_text_file(*scenario_path);
    source = *scenario_path;
  } else if (scenario) {
    text = scenario->text;
    source = "ZIMP_SESSION: configs[" + scenario->name + "]";
  }
  if (!text.empty()) {
    p.thresholds = parse_thresholds(text, source);
    p.payload_kg = scenario_payload_kg(text, source);
    p.scenario_text = text;
  }
  return p;
}

}  // namespace zimp::checks
