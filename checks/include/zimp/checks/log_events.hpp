#pragma once
// Reading LCM log events in file order, stopping at damage (the reader of record until the
// recorder's streaming reader is on main).

#include <cstdint>
#include <functional>
#include <string>

namespace zimp::checks {

struct RawEvent {
  const std::string& channel;
  int64_t timestamp;  // receive time written by the logger, us
  const void* data;
  int32_t size;
};

struct RawReadStats {
  long long bytes = 0;
  long long events = 0;
  bool damaged = false;
  long long stopped_at = 0;
};

// Calls `on_event` for each event; return false from it to stop early. Throws cli::InputError
// when the file cannot be opened or holds no LCM event at all.
RawReadStats for_each_log_event(const std::string& path, const std::function<bool(const RawEvent&)>& on_event);

}  // namespace zimp::checks
