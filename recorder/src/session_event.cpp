#include "session_event.hpp"


#include "zimp/common/build_id.hpp"
#include "zimp/common/config_files.hpp"
#include "zimp/common/sha256.hpp"

namespace zimp::recorder {

std::vector<ConfigText> read_configs(const std::vector<std::string>& paths) {
  std::vector<ConfigText> out;
  for (const std::string& path : paths) {
    const ConfigFile f = read_config_file(path);
    out.push_back({f.name, f.text, sha256_hex(f.text)});
  }
  return out;
}

std::int8_t parse_source(const std::string& name) {
  if (name == "sim") return session_t::SOURCE_SIM;
  if (name == "hardware") return session_t::SOURCE_HARDWARE;
  if (name == "replay") return session_t::SOURCE_REPLAY;
  if (name == "unknown") return session_t::SOURCE_UNKNOWN;
  throw RecorderError("source: '" + name + "' is not one of sim, hardware, replay, unknown");
}

BuildInfo this_build(std::string binary) { return {std::move(binary), project_version(), git_commit(), float_flags()}; }

BuildInfo recorder_build() { return this_build("zimp record"); }

session_t make_session_event(const RecorderOptions& opt, const std::string& session_id,
                             const std::vector<ConfigText>& configs, int piece, std::int64_t utime) {
  session_t s{};
  s.utime = utime;
  s.seq = piece;
  s.session_id = session_id;
  s.source = parse_source(opt.source);
  s.robot = opt.robot;
  s.scenario = opt.scenario;
  s.note = opt.note;
  s.piece = piece;
  s.channel_regex = opt.channel_regex;
  s.channel_regex_inverted = opt.invert;
  for (const ConfigText& c : configs) s.configs.push_back(config_file_t{c.name, c.text, c.sha256});
  s.n_configs = static_cast<int32_t>(s.configs.size());
  std::vector<BuildInfo> builds = opt.builds;
  builds.insert(builds.begin(), recorder_build());
  for (const BuildInfo& b : builds) s.builds.push_back(build_id_t{b.binary, b.version, b.git_commit, b.float_flags});
  s.n_builds = static_cast<int32_t>(s.builds.size());
  return s;
}

}  // namespace zimp::recorder
