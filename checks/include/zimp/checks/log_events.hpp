#pragma once
// LCM log events in file order (plain or zstd) through the recorder's damage-tolerant reader.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace zimp::checks {

struct RawEvent {
  std::string_view channel;
  int64_t timestamp;  // receive time written by the recorder, us
  const void* data;
  int32_t size;
};

struct RawReadStats {
  long long bytes = 0;          // file size
  long long events = 0;         // intact events read
  long long damaged_bytes = 0;  // bytes that belong to no intact event (skipped)
  long long damaged_ranges = 0;
};

// Calls `on_event` for each intact event; return false from it to stop early. Throws
// InputError when the file cannot be read or holds no intact LCM event at all.
RawReadStats for_each_log_event(const std::string& path, const std::function<bool(const RawEvent&)>& on_event);

}  // namespace zimp::checks
