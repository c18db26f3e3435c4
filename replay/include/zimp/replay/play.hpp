#pragma once
// `zimp replay --play LOG`: republishes a log on LCM paced by message utime (lcm-logplayer paces
// by the recorder's receive time), for lcm-spy or for feeding a live node.

#include <string>

namespace zimp::replay {

struct PlayOptions {
  std::string log;
  std::string lcm_url;      // empty: common's default
  double speed = 1.0;       // > 0: message time / wall time
  bool loop = false;
  double start_s = 0.0;     // from the first message's utime
  double end_s = -1.0;      // < 0: to the end
  std::string channels = ".*";  // ECMAScript regex matched against the whole channel name
};

struct PlayResult {
  long published = 0;
  double log_span_s = 0.0;   // message time covered (one pass)
  double wall_time_s = 0.0;
  int stopped_by = 0;        // the signal that ended it, 0: the log ended
};

// Events of channels without a zimp type (or that do not decode) keep their receive time's offset.
PlayResult play(const PlayOptions& options);

}  // namespace zimp::replay
