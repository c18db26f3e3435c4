#include "zimp/replay/node_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>

#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"
#include "zimp/common/process.hpp"

namespace zimp::replay {
namespace {

namespace fs = std::filesystem;

#ifdef ZIMP_CONTROLLER_BINARY
constexpr const char* kBuiltController = ZIMP_CONTROLLER_BINARY;
#else
constexpr const char* kBuiltController = nullptr;
#endif

std::string env_name(const std::string& node) {
  std::string s = node.rfind("zimp-", 0) == 0 ? node.substr(5) : node;
  for (char& c : s) c = c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return "ZIMP_" + s + "_BIN";
}

// Candidates in order: the environment, the build tree (node binaries sit in their part's
// folder: controller/zimp-controller, controller/zimp-observer), PATH.
std::vector<std::string> candidates(const std::string& node) {
  std::vector<std::string> c;
  if (const char* e = std::getenv(env_name(node).c_str()); e != nullptr && *e != '\0') c.emplace_back(e);
  if (kBuiltController != nullptr) {
    const fs::path built = fs::path(kBuiltController).parent_path() / node;
    if (fs::exists(built)) c.push_back(built.string());
  }
  if (auto p = find_program(node)) c.push_back(*p);
  return c;
}

std::vector<NodeChannel> channels(const nlohmann::json& a) {
  std::vector<NodeChannel> out;
  for (const auto& c : a) out.push_back({c.at("channel").get<std::string>(), c.at("type").get<std::string>()});
  return out;
}

std::string known_list() {
  std::string s;
  for (const std::string& n : known_nodes()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

bool NodeIo::is_input(const std::string& channel) const {
  return std::any_of(inputs.begin(), inputs.end(), [&](const NodeChannel& c) { return c.channel == channel; });
}
bool NodeIo::is_output(const std::string& channel) const {
  return std::any_of(outputs.begin(), outputs.end(), [&](const NodeChannel& c) { return c.channel == channel; });
}

const std::vector<std::string>& known_nodes() {
  static const std::vector<std::string> nodes{"zimp-controller", "zimp-observer"};
  return nodes;
}

NodeIo describe_node(const std::string& node) {
  const bool plain_name = node.find('/') == std::string::npos && node.rfind("zimp-", 0) == 0;
  const std::vector<std::string> paths = plain_name ? candidates(node) : std::vector<std::string>{};
  if (paths.empty()) {
    throw InputError("unknown node '" + node + "': no " + env_name(node) + ", build-tree or PATH binary of that name (known: " +
                     known_list() + ")");
  }
  const CapturedRun run = run_captured(node, {paths.front(), "--describe-io"});
  const ExitStatus& status = run.status;
  const std::string& text = run.out;
  if (!status.ok()) throw InputError("unknown node '" + node + "': " + paths.front() + " --describe-io " + status.describe());
  const nlohmann::json j = parse_json(text, paths.front() + " --describe-io");
  NodeIo io;
  try {
    io.node = j.at("node").get<std::string>();
    io.binary = paths.front();
    const nlohmann::json& b = j.at("build");
    io.build = b.at("version").get<std::string>() + " " + b.at("git_commit").get<std::string>() + " (" +
               b.at("float_flags").get<std::string>() + ")";
    io.event_source = j.at("event_source").get<std::string>();
    io.tick = j.at("tick").get<std::string>();
    io.tick_output = j.at("tick_output").get<std::string>();
    io.recorded_prefix = j.at("recorded_prefix").get<std::string>();
    io.inputs = channels(j.at("inputs"));
    io.outputs = channels(j.at("outputs"));
    io.machine_measurements = j.at("machine_measurements").get<std::vector<std::string>>();
    io.config_options = j.at("config_options").get<std::map<std::string, std::string>>();
    io.replay_options = j.at("replay_options").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(paths.front() + " --describe-io: " + e.what());
  }
  if (io.replay_options.size() != 2) throw InputError(paths.front() + " --describe-io: replay_options: expected 2 options");
  return io;
}

}  // namespace zimp::replay
