#pragma once
// The config options a replayed node starts with: the recorded ones by default (the texts in
// ZIMP_SESSION, written out under DIR in their recorded layout, the scenario's files found by
// zimp-sim --describe, as `zimp session` gave them to the live node), the controller role
// replaced by --config when given.

#include <cstdint>
#include <string>
#include <vector>

#include "zimp/replay/node_io.hpp"

namespace zimp::replay {

// The config texts of a ZIMP_SESSION written under DIR in their recorded layout (names made
// relative to their common folder); the paths written, the scenario first. Empty without configs.
std::vector<std::string> write_recorded_configs(const std::vector<std::uint8_t>& session_bytes, const std::string& dir);

std::vector<std::string> node_config_args(const std::vector<std::uint8_t>& session_bytes, const NodeIo& io,
                                          const std::string& config_override, const std::string& dir,
                                          const std::string& log);

}  // namespace zimp::replay
