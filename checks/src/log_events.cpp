#include "zimp/checks/log_events.hpp"

#include <filesystem>

#include "zimp/common/error.hpp"
#include "zimp/recorder/log_reader.hpp"

namespace zimp::checks {

RawReadStats for_each_log_event(const std::string& path, const std::function<bool(const RawEvent&)>& on_event) {
  std::error_code ec;
  RawReadStats stats;
  stats.bytes = static_cast<long long>(std::filesystem::file_size(path, ec));
  if (ec) throw InputError(path + ": cannot read (" + ec.message() + ")");
  try {
    recorder::LogReader reader(path);
    while (const recorder::LogEvent* e = reader.next()) {
      ++stats.events;
      if (!on_event(RawEvent{e->channel, e->timestamp_us, e->data, static_cast<int32_t>(e->size)})) break;
    }
    stats.damaged_bytes = static_cast<long long>(reader.damaged_bytes());
    stats.damaged_ranges = static_cast<long long>(reader.damaged_range_count());
  } catch (const std::bad_alloc&) {
    throw InputError(path + ": the log reader ran out of memory on a damaged event after " + std::to_string(stats.events) +
                          " intact events (try zimp log repair)");
  }
  if (stats.events == 0 && stats.bytes > 0) throw InputError(path + ": not an LCM log (no intact event in it)");
  return stats;
}

}  // namespace zimp::checks
