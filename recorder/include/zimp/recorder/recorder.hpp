#pragma once
// The recording engine behind `zimp record`, usable in-process (the `zimp session` runner
// starts and stops it around a simulated session):
//
//   zimp::recorder::RecorderOptions opt;
//   opt.lcm_url = zimp::lcm_url_for_port(7667);
//   opt.output = "out/run.lcmlog";
//   zimp::recorder::Recorder rec(opt);   // validates; throws RecorderError naming the field
//   rec.start();                          // subscribes, writes the ZIMP_SESSION event
//   ...                                   // rec.status() any time; rec.failed() on a full disk
//   nlohmann::json manifest = rec.stop(); // flushes, closes, writes PATH.json beside each piece
//
// Two threads: one receives (lcm_handle) into a bounded queue and never blocks the bus, one
// writes. A message that does not fit in the queue is dropped and counted per channel; gaps in
// the `seq` of zimp messages are counted per channel. Both are in every status and manifest.

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "zimp/common/error.hpp"
#include "zimp/common/lcm_url.hpp"

namespace zimp::recorder {

// A bad option (bad input for the exit codes), or the bus or the output could not be opened.
class RecorderError : public InputError {
 public:
  using InputError::InputError;
};

// A binary taking part in the session, as the ZIMP_SESSION event lists it.
struct BuildInfo {
  std::string binary;
  std::string version;
  std::string git_commit;
  std::string float_flags;
};

// `binary` as this build: the project version, git commit and floating-point flags
// (common/build_id.hpp). Every binary a session lists was built with the recorder's build.
BuildInfo this_build(std::string binary);

struct RecorderOptions {
  // Empty: no bus; the messages come from record() (a session that runs its nodes in process).
  std::string lcm_url = default_lcm_url();
  std::string channel_regex = ".*";  // ECMAScript, matched against the whole channel name
  bool invert = false;               // record the channels that do NOT match
  // Log path. With splitting the pieces are STEM-000.EXT, STEM-001.EXT, ... (EXT from output).
  std::string output;
  std::uint64_t split_bytes = 0;  // start a new piece past this many bytes (0: never)
  double split_seconds = 0;       // start a new piece after this long (0: never)
  bool compress = false;          // zstd each piece once it is closed (PIECE.zst)
  std::uint64_t queue_bytes = 256ull << 20;   // memory cap of the receive-to-writer queue
  std::uint64_t recv_buf_size = 16ull << 20;  // socket receive buffer asked of the kernel (udpm)
  std::uint64_t disk_quota = 0;               // stop cleanly past this many log bytes (0: none)
  double sync_interval_s = 1.0;               // fdatasync period (power loss loses at most this)
  // The recorder's status on the bus for the operator's terminal (channel::kRecorderStatus, an
  // event_t from "zimp-record" every status_period_s, kind recorder_status or recorder_stopped);
  // empty: none. Off for a session that runs its nodes in process (its log must stay a function
  // of the nodes' outputs); on for `zimp record` and `zimp live`.
  std::string status_channel;
  double status_period_s = 1.0;
  // What the ZIMP_SESSION event says.
  std::vector<std::string> config_paths;      // read now; text and SHA-256 go in the event
  std::string note;
  std::string scenario;
  std::string source = "unknown";             // sim | hardware | replay | unknown
  std::string robot = "aliengo";
  std::string session_id;                     // generated (UTC time + pid) when empty
  std::vector<BuildInfo> builds;  // other binaries taking part; the recorder adds itself
};

struct RecorderStatus {
  double elapsed_s = 0;
  std::uint64_t events = 0;      // written
  std::uint64_t bytes = 0;       // log bytes written, all pieces
  std::uint64_t drops = 0;       // queue overflows
  std::uint64_t gaps = 0;        // missing by seq
  std::optional<std::uint64_t> socket_drops;  // dropped by the kernel (socket buffer full), all channels
  std::uint64_t queue_bytes = 0;
  std::uint64_t queue_peak_bytes = 0;
  int pieces = 0;
  std::string error;             // why recording stopped on its own (disk full, quota)
};

class Recorder {
 public:
  explicit Recorder(RecorderOptions options);  // throws RecorderError on a bad option
  ~Recorder();                                 // stop() if still running
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void start();             // throws RecorderError if LCM or the first piece cannot be opened
  // Records one message as if received now (lcm_url empty: the only way in). Never drops: it
  // waits while the writer catches up. From one thread at a time, and not beside a bus.
  void record(const std::string& channel, const void* data, std::size_t size);
  nlohmann::json stop();    // idempotent; the session manifest (all pieces)
  RecorderStatus status() const;
  bool failed() const;      // stopped on its own (disk full, quota); stop() still writes manifests
  const std::vector<std::string>& warnings() const;  // e.g. the kernel capping recv_buf_size
  const std::string& session_id() const;
  std::string lcm_url() const;  // with recv_buf_size added

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// "one line" status: "12.0 s  240012 events  5.2 MB  0 dropped  0 missing by seq  queue 0.1 MB"
std::string format_status(const RecorderStatus& s);
// "1234 events, 5.6 MB, 0 dropped, 0 missing" (+ ", STOPPED: why"): the status event's text.
std::string format_status_short(const RecorderStatus& s);

}  // namespace zimp::recorder
