#pragma once
// From a recorded log to a node's feed. Each recorded output of the node names its inputs
// (channel, seq, utime); outputs that name the same tick message (ALIENGO_STATE seq N) are one
// step. For each step, in the recorded order of its tick output (ALIENGO_COMMAND), the feed
// holds the inputs the step's outputs name (each only when it is not the one fed last on its
// channel), then the recorded outputs that carry machine measurements (as data, on
// RECORDED/CHANNEL), then the tick message. The feed is a plain LCM log.

#include <cstdint>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "zimp/common/error.hpp"
#include "zimp/replay/node_io.hpp"

namespace zimp::replay {

// A log without the channel the node steps on, or without any of the node's tick outputs (a log
// recorded without that node): the suite skips such a node for such a log.
class NoInputsError : public InputError {
 public:
  using InputError::InputError;
};

// One output message of the node, recorded or replayed.
struct Output {
  std::string channel;
  std::vector<std::uint8_t> bytes;
  std::int64_t utime = 0, seq = 0;
  std::int64_t tick_seq = -1, tick_utime = 0;  // the tick message it names
};

struct RecordedLog {
  std::vector<std::uint8_t> session;  // the ZIMP_SESSION event's bytes (empty: none)
  long steps = 0;
  long compared_outputs = 0;          // the node's outputs of the steps fed
  std::optional<std::pair<std::int64_t, std::int64_t>> unfed_step;  // (tick seq, utime): the log ends inside it
  long unreplayable_outputs = 0;      // the node's outputs that name no tick (a refused packet's event)
  std::int64_t first_tick_utime = 0, last_tick_utime = 0;
  std::string damage;                 // empty, or where reading stopped and why
};

// Reads LOG (up to its first damage) and writes the feed to FEED. Throws InputError naming the
// log and the channel for a log without the node's inputs or outputs, a type hash that is not
// this build's, or an input an output names that the log does not hold.
RecordedLog build_feed(const std::string& log, const NodeIo& io, const std::string& feed);

// The node's recorded outputs of the steps the feed holds, in recorded order: what the replayed
// ones are compared with. A second read of LOG, up to the same damage, so that it can run while
// the node steps over the feed (zimp and the node then share the machine's cores); throws
// InputError when it does not find the outputs build_feed found (the log changed in between).
std::vector<Output> recorded_outputs(const std::string& log, const NodeIo& io, const RecordedLog& rec);

// The node's outputs in a (replayed) log, in order.
std::vector<Output> read_outputs(const std::string& log, const NodeIo& io);

}  // namespace zimp::replay
