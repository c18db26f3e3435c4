#include "zimp/checks/log_events.hpp"

#include <filesystem>
#include <lcm/lcm-cpp.hpp>

#include "zimp/cli/verb.hpp"

namespace zimp::checks {

RawReadStats for_each_log_event(const std::string& path, const std::function<bool(const RawEvent&)>& on_event) {
  std::error_code ec;
  RawReadStats stats;
  stats.bytes = static_cast<long long>(std::filesystem::file_size(path, ec));
  if (ec) throw cli::InputError(path + ": cannot read (" + ec.message() + ")");
  lcm::LogFile log(path, "r");
  if (!log.good()) throw cli::InputError(path + ": cannot open as an LCM log");
  std::string channel;
  bool stopped_by_caller = false;
  // Where the intact events end: LCM's reader skips garbage and drops a truncated last event
  // silently, so the bytes it accounts for tell where damage begins.
  long long intact = 0;
  constexpr long long kEventHeader = 4 + 8 + 8 + 4 + 4;  // sync, event number, timestamp, two lengths
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    ++stats.events;
    intact += kEventHeader + static_cast<long long>(e->channel.size()) + e->datalen;
    channel = e->channel;
    if (!on_event(RawEvent{channel, e->timestamp, e->data, e->datalen})) {
      stopped_by_caller = true;
      break;
    }
  }
  stats.stopped_at = intact;
  stats.damaged = !stopped_by_caller && intact < stats.bytes;
  if (stats.events == 0 && stats.bytes > 0) throw cli::InputError(path + ": not an LCM log (no event could be read)");
  return stats;
}

}  // namespace zimp::checks
