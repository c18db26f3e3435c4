#pragma once
// A node as replay knows it: its binary and what `NODE --describe-io` says (the channels it
// reads and writes, the one it ticks on, the fields that measure the machine, how it takes its
// configs and a feed). Nothing else of a node is known here, so a new node (zimp-observer)
// replays as soon as its binary answers --describe-io.

#include <map>
#include <string>
#include <vector>

namespace zimp::replay {

struct NodeChannel {
  std::string channel, type;
};

struct NodeIo {
  std::string node;                  // "zimp-controller"
  std::string binary;                // the path that ran
  std::string build;                 // "VERSION GIT_COMMIT" of that binary
  std::string event_source;          // its ZIMP_EVENTs' source
  std::string tick;                  // the input channel each step answers
  std::string tick_output;           // the output published last in each step
  std::string recorded_prefix;       // feed channel prefix of recorded outputs given as data
  std::vector<NodeChannel> inputs, outputs;
  std::vector<std::string> machine_measurements;       // "CHANNEL.field": not compared by default
  std::map<std::string, std::string> config_options;   // role -> option ("controller" -> "--config")
  std::vector<std::string> replay_options;             // {feed option, out option}

  bool is_input(const std::string& channel) const;
  bool is_output(const std::string& channel) const;
};

// The nodes the build knows (the suite replays each on every log that has its tick channel).
const std::vector<std::string>& known_nodes();

// $ZIMP_<NODE>_BIN (zimp-controller: ZIMP_CONTROLLER_BIN), the build tree, PATH. Throws
// InputError "unknown node 'X' ..." when none answers --describe-io.
NodeIo describe_node(const std::string& node);

}  // namespace zimp::replay
