#pragma once
// The ZIMP_SESSION event that opens every piece of a recording.

#include <cstdint>
#include <string>
#include <vector>

#include "zimp/recorder/recorder.hpp"
#include "zimp/session_t.hpp"

namespace zimp::recorder {

struct ConfigText {
  std::string name;  // path as given
  std::string text;
  std::string sha256;
};

// Reads each config file; RecorderError "PATH: cannot read config (...)" otherwise.
std::vector<ConfigText> read_configs(const std::vector<std::string>& paths);

// SOURCE_* of session_t for "sim", "hardware", "replay", "unknown"; RecorderError otherwise.
std::int8_t parse_source(const std::string& name);

session_t make_session_event(const RecorderOptions& opt, const std::string& session_id,
                             const std::vector<ConfigText>& configs, int piece, std::int64_t utime);

// This binary's build: version and git commit as configured.
BuildInfo recorder_build();

}  // namespace zimp::recorder
