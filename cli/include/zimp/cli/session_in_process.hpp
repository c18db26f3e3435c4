#pragma once
// The in-process runner of lockstep sessions (replay/session.hpp's InProcessRunner): the sim and
// controller nodes' step functions in one loop, writing the log the node binaries would.

#include <string>

#include "zimp/replay/session.hpp"

namespace zimp::cli {

// "" when the scenario ran to its end (or fell: that is the sim's to say, in the log); throws
// InputError for a bad scenario or controller config.
std::string run_session_in_process(const replay::InProcessRun& run);

}  // namespace zimp::cli
