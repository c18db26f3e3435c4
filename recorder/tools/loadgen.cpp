// zimp_lcm_loadgen: publishes zimp messages on up to 10 channels at a fixed combined rate, for
// recorder tests and the recorder benchmark. Each channel carries its real zimp type with utime
// and seq filled in; --skip drops chosen seq numbers so that gap accounting can be checked.
#include <lcm/lcm.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "zimp/common/lcm_url.hpp"
#include "zimp/channels.hpp"
#include "zimp/recorder/log_format.hpp"

namespace {

struct Channel {
  std::string name;
  std::vector<std::uint8_t> bytes;  // one encoded message; utime and seq patched per send
  std::set<std::int64_t> skip;
  std::int64_t next_seq = 0;
  std::uint64_t sent = 0;
  std::uint64_t skipped = 0;
};

template <typename Msg>
std::vector<std::uint8_t> encode_default() {
  Msg m{};
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

std::vector<Channel> all_channels() {
  std::vector<Channel> out;
  // The session event and the recorder's status are the recorder's own, not the robot's traffic.
#define ZIMP_LOADGEN_CHANNEL(name, Type)                                                        \
  if (std::string(name) != ::zimp::channel::kSession && std::string(name) != ::zimp::channel::kRecorderStatus) \
    out.push_back(Channel{name, encode_default<Type>(), {}, 0, 0, 0});
  ZIMP_FOR_EACH_CHANNEL(ZIMP_LOADGEN_CHANNEL)
#undef ZIMP_LOADGEN_CHANNEL
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"zimp_lcm_loadgen: publish zimp messages at a fixed combined rate"};
  std::string url = zimp::default_lcm_url();
  double rate = 20000;
  double duration = 1;
  std::size_t n_channels = 10;
  std::vector<std::string> skips;
  double start_delay = 0;
  app.add_option("--lcm-url", url, "LCM URL")->capture_default_str();
  app.add_option("--rate", rate, "messages per second, all channels together")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--duration", duration, "seconds")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--channels", n_channels, "how many channels (1..10), round robin")->capture_default_str()->check(CLI::Range(1, 10));
  app.add_option("--skip", skips, "CHANNEL:SEQ not to publish (repeatable), e.g. ARM_STATE:5");
  app.add_option("--start-delay", start_delay, "seconds to wait before publishing (lets subscribers join)");
  CLI11_PARSE(app, argc, argv);

  std::vector<Channel> channels = all_channels();
  channels.resize(n_channels);
  for (const std::string& s : skips) {
    const auto colon = s.rfind(':');
    bool found = false;
    for (Channel& c : channels) {
      if (colon != std::string::npos && c.name == s.substr(0, colon)) {
        c.skip.insert(std::stoll(s.substr(colon + 1)));
        found = true;
      }
    }
    if (!found) {
      std::cerr << "zimp_lcm_loadgen: --skip " << s << ": no such channel among the first " << n_channels << "\n";
      return 2;
    }
  }
  lcm_t* lcm = lcm_create(url.c_str());
  if (!lcm) {
    std::cerr << "zimp_lcm_loadgen: --lcm-url: cannot open " << url << "\n";
    return 2;
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(start_delay));

  const auto total = static_cast<std::uint64_t>(rate * duration);
  const auto t0 = std::chrono::steady_clock::now();
  const auto wall0 = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::uint64_t publish_errors = 0;
  for (std::uint64_t k = 0; k < total; ++k) {
    const auto due = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(static_cast<double>(k) / rate));
    if (due > std::chrono::steady_clock::now()) std::this_thread::sleep_until(due);
    Channel& c = channels[k % channels.size()];
    const std::int64_t seq = c.next_seq++;
    if (c.skip.count(seq)) {
      ++c.skipped;
      continue;
    }
    const std::int64_t utime = wall0 + static_cast<std::int64_t>(1e6 * static_cast<double>(k) / rate);
    zimp::recorder::store_be64(c.bytes.data() + 8, static_cast<std::uint64_t>(utime));
    zimp::recorder::store_be64(c.bytes.data() + 16, static_cast<std::uint64_t>(seq));
    if (lcm_publish(lcm, c.name.c_str(), c.bytes.data(), static_cast<unsigned>(c.bytes.size())) != 0) ++publish_errors;
    ++c.sent;
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  lcm_destroy(lcm);

  nlohmann::json out;
  std::uint64_t sent = 0;
  for (const Channel& c : channels) {
    out["channels"][c.name] = {{"sent", c.sent}, {"skipped", c.skipped}, {"bytes", c.bytes.size()}};
    sent += c.sent;
  }
  out["sent"] = sent;
  out["publish_errors"] = publish_errors;
  out["elapsed_s"] = elapsed;
  out["achieved_rate_hz"] = static_cast<double>(total) / elapsed;
  std::cout << out.dump(2) << std::endl;
  return publish_errors == 0 ? 0 : 1;
}
