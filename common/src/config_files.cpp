#include "zimp/common/config_files.hpp"

#include <filesystem>
#include <map>

#include <yaml-cpp/yaml.h>

#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"

namespace zimp {
namespace {

namespace fs = std::filesystem;

std::string absolute_normal(const fs::path& p) { return fs::absolute(p).lexically_normal().string(); }

bool is_yaml(const fs::path& p) { return p.extension() == ".yaml" || p.extension() == ".yml"; }

// Every scalar of a YAML document that names an existing file relative to `dir`.
void collect_named(const YAML::Node& node, const fs::path& dir, std::vector<fs::path>& out) {
  if (node.IsScalar()) {
    const std::string& s = node.Scalar();
    if (s.empty() || s.size() > 4096) return;
    std::error_code ec;
    const fs::path p = fs::path(s).is_absolute() ? fs::path(s) : dir / s;
    if (fs::is_regular_file(p, ec)) out.push_back(p.lexically_normal());
  } else if (node.IsSequence()) {
    for (const YAML::Node& n : node) collect_named(n, dir, out);
  } else if (node.IsMap()) {
    for (const auto& kv : node) collect_named(kv.second, dir, out);
  }
}

// `seen`: absolute path -> the path as named.
void walk_config(const fs::path& file, std::map<std::string, std::string>& seen) {
  YAML::Node doc;
  try {
    doc = YAML::Load(read_text_file(file.string()));
  } catch (const YAML::Exception& e) {
    throw InputError(file.string() + ": not YAML (" + e.msg + ")");
  }
  std::vector<fs::path> named;
  collect_named(doc, file.parent_path(), named);
  for (const fs::path& p : named) {
    if (!seen.emplace(absolute_normal(p), p.string()).second) continue;
    if (is_yaml(p)) walk_config(p, seen);
  }
}

}  // namespace

std::vector<std::string> config_files_named_by(const std::string& config_path) {
  std::map<std::string, std::string> seen;
  walk_config(config_path, seen);
  seen.erase(absolute_normal(config_path));
  std::vector<std::string> out;
  for (const auto& [absolute, as_named] : seen) out.push_back(as_named);  // sorted by absolute path
  return out;
}

std::vector<std::string> configs_and_what_they_name(const std::vector<std::string>& config_paths) {
  std::vector<std::string> out;
  std::map<std::string, bool> seen;
  const auto add = [&](const std::string& p) {
    if (seen.emplace(absolute_normal(p), true).second) out.push_back(p);
  };
  for (const std::string& f : config_paths) add(f);
  for (const std::string& f : config_paths) {
    for (const std::string& named : config_files_named_by(f)) add(named);
  }
  return out;
}

ConfigFile read_config_file(const std::string& path) { return {path, read_text_file(path)}; }

ConfigReader open_config(const ConfigFile& file) { return ConfigReader(file.text, file.name); }

RobotParams load_robot_config(const std::string& path) { return parse_robot_config(read_text_file(path), path); }
ArmParams load_arm_config(const std::string& path) { return parse_arm_config(read_text_file(path), path); }
GaitParams load_gait_config(const std::string& path) { return parse_gait_config(read_text_file(path), path); }

}  // namespace zimp
