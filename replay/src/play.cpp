#include "zimp/replay/play.hpp"

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <optional>
#include <regex>

#include "wire.hpp"
#include "zimp/channels.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/common/stop_signals.hpp"
#include "zimp/recorder/log_reader.hpp"

namespace zimp::replay {

PlayResult play(const PlayOptions& o) {
  if (!(o.speed > 0)) throw InputError("--speed: must be > 0");
  if (o.end_s >= 0 && o.end_s <= o.start_s) throw InputError("--end: must be after --start");
  std::regex select;
  try {
    select = std::regex(o.channels, std::regex::ECMAScript);
  } catch (const std::regex_error& e) {
    throw InputError("--channels '" + o.channels + "': " + e.what());
  }
  const std::string url = o.lcm_url.empty() ? default_lcm_url() : o.lcm_url;
  lcm::LCM lcm(url);
  if (!lcm.good()) throw InputError("--lcm-url '" + url + "': cannot open LCM");
  const StopSignals stop;
  PlayResult r;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  do {
    recorder::LogReader reader(o.log);
    std::optional<std::int64_t> first_utime;  // of the log: --start and --end count from it
    std::optional<std::int64_t> first_receive;
    std::optional<Clock::time_point> pass_start;
    std::int64_t last_utime = 0;
    while (const recorder::LogEvent* ev = reader.next()) {
      if (!first_receive) first_receive = ev->timestamp_us;
      // Message time. ZIMP_SESSION's utime is the recorder's wall clock: it goes out at once; a
      // channel without a utime keeps its receive time's offset from the first event.
      const bool session = ev->channel == channel::kSession;
      const auto us = session ? std::nullopt : utime_seq(ev->channel, ev->data, ev->size);
      if (!first_utime && us) first_utime = us->utime;
      const std::int64_t origin = first_utime.value_or(0);
      const std::int64_t t = session ? origin : us ? us->utime : origin + ev->timestamp_us - *first_receive;
      const double at_s = 1e-6 * static_cast<double>(t - origin);
      if (at_s < o.start_s || !std::regex_match(ev->channel.begin(), ev->channel.end(), select)) continue;
      if (o.end_s >= 0 && at_s >= o.end_s) break;
      if (!pass_start) pass_start = Clock::now();
      const double due_s = (at_s - o.start_s) / o.speed;
      const double now_s = std::chrono::duration<double>(Clock::now() - *pass_start).count();
      if (due_s > now_s) {
        if (const int sig = stop.wait(due_s - now_s); sig != 0) {
          r.stopped_by = sig;
          r.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
          return r;
        }
      }
      lcm.publish(std::string(ev->channel), ev->data, static_cast<unsigned int>(ev->size));
      ++r.published;
      last_utime = t;
      r.log_span_s = std::max(r.log_span_s, 1e-6 * static_cast<double>(last_utime - origin) - o.start_s);
    }
  } while (o.loop);
  r.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

}  // namespace zimp::replay
