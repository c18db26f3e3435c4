#pragma once
// What the replay modes of zimp-controller and zimp-observer share (replay/README.md): the
// `--describe-io` document, and stepping a node over the feed `zimp replay` builds from a log
// (each tick's inputs exactly as the recorded outputs name them, in recorded order, then the
// tick's state) into an output log. Both files are plain LCM logs, read and written with LCM's
// own LogFile: the nodes need no log library. Each node says only which channels it reads and
// writes and what one message of each does (node/replay_mode.cpp, observer_node/replay_mode.cpp).

#include <lcm/lcm-cpp.hpp>

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "zimp/event_t.hpp"
#include "zimp/safe_decode.hpp"

namespace zimp::node_replay {

// A recorded output the feed carries as data (a machine measurement) is on this prefix + its channel.
inline constexpr std::string_view kRecordedPrefix = "RECORDED/";

template <typename T>
nlohmann::json channel_json(const char* channel) {
  return {{"channel", channel}, {"type", T::getTypeName()}};
}

// The node's side of the --describe-io contract (replay/node_io.hpp reads it).
struct NodeDescription {
  std::string node;                // binary name, "zimp-observer"
  std::string event_source;        // its ZIMP_EVENTs' source
  std::string tick;                // the input channel each step answers
  std::string tick_output;         // the output published last in each step
  nlohmann::json inputs, outputs;  // arrays of channel_json
  std::vector<std::string> machine_measurements;      // "CHANNEL.field": fed as data, not compared by default
  std::map<std::string, std::string> config_options;  // scenario role -> option ("observer" -> "--config")
};

// The JSON text, with the build, the recorded prefix and the replay options added.
std::string describe_io(const NodeDescription& d);

// The feed and the output log of one replay. next() gives the feed's events in order;
// write() appends one output with its utime as the event time.
class ReplayFiles {
 public:
  ReplayFiles(const std::string& feed_path, const std::string& out_path);
  const lcm::LogEvent* next() { return feed_.readNextEvent(); }

  template <typename T>
  void write(const char* channel, const T& msg) {
    buffer_.resize(static_cast<std::size_t>(msg.getEncodedSize()));
    msg.encode(buffer_.data(), 0, static_cast<int>(buffer_.size()));
    write_bytes(channel, msg.utime, buffer_);
  }

 private:
  void write_bytes(const char* channel, std::int64_t utime, std::string& bytes);
  lcm::LogFile feed_, out_;
  std::string buffer_;
};

// Decodes one feed event through the schema walk; false for bytes that are not one intact message.
template <typename T>
bool decode(const lcm::LogEvent& ev, T& msg) {
  return safe_decode(ev.data, static_cast<std::size_t>(ev.datalen), msg);
}

}  // namespace zimp::node_replay
