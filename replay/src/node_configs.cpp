#include "node_configs.hpp"

#include <filesystem>

#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/replay/session.hpp"
#include "zimp/safe_decode.hpp"
#include "zimp/session_t.hpp"

namespace zimp::replay {
namespace {

namespace fs = std::filesystem;

fs::path common_root(const std::vector<fs::path>& paths) {
  fs::path root = paths.front().parent_path();
  for (const fs::path& p : paths) {
    while (!root.empty() && std::mismatch(root.begin(), root.end(), p.begin(), p.end()).first != root.end()) {
      root = root.parent_path();
    }
  }
  return root;
}

}  // namespace

std::vector<std::string> write_recorded_configs(const std::vector<std::uint8_t>& session_bytes, const std::string& dir) {
  session_t s;
  if (session_bytes.empty() || !safe_decode(session_bytes.data(), session_bytes.size(), s) || s.n_configs == 0) return {};
  // The recorded files under DIR, their names made absolute against one virtual root.
  std::vector<fs::path> names;
  for (const config_file_t& c : s.configs) names.push_back((fs::path("/recorded") / c.name).lexically_normal());
  const fs::path root = common_root(names);
  std::vector<std::string> written;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const fs::path out = fs::path(dir) / names[i].lexically_relative(root);
    make_directories(out.parent_path().string());
    write_text_file(out.string(), s.configs[i].text);
    written.push_back(out.string());
  }
  return written;
}

std::vector<std::string> node_config_args(const std::vector<std::uint8_t>& session_bytes, const NodeIo& io,
                                          const std::string& config_override, const std::string& dir,
                                          const std::string& log) {
  // The node's own config is the role it takes as --config; --config on zimp replay replaces it.
  constexpr const char* kConfigOption = "--config";
  std::string main_role;
  for (const auto& [role, option] : io.config_options) {
    if (option == kConfigOption) main_role = role;
  }
  const std::vector<std::string> written = write_recorded_configs(session_bytes, dir);
  if (written.empty()) {
    if (config_override.empty()) throw InputError(log + ": no recorded configs in ZIMP_SESSION: give --config");
    return {kConfigOption, config_override};
  }
  ScenarioFacts sc;
  try {
    sc = describe_scenario(sim_binary(), written.front());  // the scenario is the first config recorded
  } catch (const InputError& e) {
    if (config_override.empty()) {
      throw InputError(log + ": the recorded scenario does not describe (" + std::string(e.what()) + "): give --config");
    }
    return {kConfigOption, config_override};
  }
  // Each role the node declares, from the recorded scenario (as `zimp session` gave it live).
  std::vector<std::string> args;
  for (const auto& [role, option] : io.config_options) {
    const std::string value = role == main_role && !config_override.empty() ? config_override : sc.role(role);
    if (value.empty()) {
      if (role == main_role) throw InputError(log + ": the recorded scenario names no " + role + " config: give --config");
      continue;
    }
    args.push_back(option);
    args.push_back(value);
  }
  return args;
}

}  // namespace zimp::replay
