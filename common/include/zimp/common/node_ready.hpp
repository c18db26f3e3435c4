#pragma once
// How a node on a bus tells whoever started it that it is subscribed: one line, "ready", on
// stdout. A harness starts the next node (the sim, which publishes the first state) only after
// it, not after a guessed pause: a node that missed the first state would make the run's log
// depend on the machine's load.

#include <string>

namespace zimp {

inline constexpr const char* kNodeReadyLine = "ready";

// Prints the line and flushes (a redirected stdout is block-buffered).
void announce_ready();

// True when the file (a node's redirected stdout) holds the line.
bool output_says_ready(const std::string& stdout_path);

}  // namespace zimp
