// The log reader and writer: round trips (plain and zstd) and interoperability with LCM's own
// lcm::LogFile, in both directions.
#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>

#include "../cli/run_command.hpp"
#include "log_fixtures.hpp"
#include "zimp/recorder/log_stats.hpp"
#include "zimp/recorder/log_tools.hpp"
#include "zimp/recorder/zimp_message.hpp"

namespace zimp::test {
namespace {

TEST(LogIo, RoundTripPlainAndCompressed) {
  const std::string dir = scratch_dir("log_roundtrip");
  const auto events = sample_events(200);
  for (bool compress : {false, true}) {
    const std::string path = dir + (compress ? "/a.lcmlog.zst" : "/a.lcmlog");
    write_log(path, events, compress);
    recorder::LogReader reader(path);
    const auto got = read_all(reader);
    ASSERT_EQ(got.size(), events.size());
    for (std::size_t i = 0; i < events.size(); ++i) {
      EXPECT_TRUE(same(events[i], got[i])) << "event " << i;
      EXPECT_EQ(got[i].offset, events[i].offset);
    }
    EXPECT_EQ(reader.damaged_bytes(), 0u);
    EXPECT_EQ(reader.offset(), events.back().end());
  }
  // Compression is picked by content, not name: a .zst renamed still reads.
  std::filesystem::rename(dir + "/a.lcmlog.zst", dir + "/renamed.lcmlog");
  EXPECT_EQ(read_all(dir + "/renamed.lcmlog").size(), events.size());
}

TEST(LogIo, LcmLogFileReadsWhatWeWrite) {
  const std::string path = scratch_dir("log_lcm_reads") + "/a.lcmlog";
  const auto events = sample_events(50);
  write_log(path, events);
  lcm::LogFile log(path, "r");
  ASSERT_TRUE(log.good());
  std::size_t i = 0;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    ASSERT_LT(i, events.size());
    EXPECT_EQ(ev->eventnum, static_cast<int64_t>(i));
    EXPECT_EQ(ev->channel, events[i].channel);
    EXPECT_EQ(ev->timestamp, events[i].timestamp_us);
    ASSERT_EQ(static_cast<std::size_t>(ev->datalen), events[i].data.size());
    EXPECT_TRUE(std::equal(events[i].data.begin(), events[i].data.end(), static_cast<const std::uint8_t*>(ev->data)));
    ++i;
  }
  EXPECT_EQ(i, events.size());
}

TEST(LogIo, WeReadWhatLcmLogFileWrites) {
  const std::string path = scratch_dir("log_we_read") + "/a.lcmlog";
  const auto events = sample_events(50);
  {
    lcm::LogFile log(path, "w");
    ASSERT_TRUE(log.good());
    for (const auto& e : events) {
      lcm::LogEvent ev{};
      ev.timestamp = e.timestamp_us;
      ev.channel = e.channel;
      ev.datalen = static_cast<int32_t>(e.data.size());
      ev.data = const_cast<std::uint8_t*>(e.data.data());
      ASSERT_EQ(log.writeEvent(&ev), 0);
    }
  }
  const auto got = read_all(path);
  ASSERT_EQ(got.size(), events.size());
  for (std::size_t i = 0; i < events.size(); ++i) EXPECT_TRUE(same(events[i], got[i])) << i;
}

TEST(ZimpMessage, StampReadsUtimeAndSeqOfKnownTypesOnly) {
  arm_state_t m{};
  m.utime = 123456789;
  m.seq = 42;
  const auto bytes = encode(m);
  const auto stamp = recorder::zimp_stamp(bytes.data(), bytes.size());
  ASSERT_TRUE(stamp);
  EXPECT_EQ(stamp->utime, 123456789);
  EXPECT_EQ(stamp->seq, 42);
  EXPECT_STREQ(stamp->type_name, "arm_state_t");
  EXPECT_TRUE(recorder::decodes_exactly(bytes.data(), bytes.size()));
  EXPECT_FALSE(recorder::decodes_exactly(bytes.data(), bytes.size() - 1));
  auto other = bytes;
  other[0] ^= 1;  // not a zimp hash any more
  EXPECT_FALSE(recorder::zimp_stamp(other.data(), other.size()));
  EXPECT_FALSE(recorder::zimp_stamp(bytes.data(), 10));
}

TEST(LogStats, CountsGapsFromSeqExactly) {
  recorder::LogStats stats;
  for (std::int64_t seq : {0, 1, 2, 5, 6, 10, 11, 11}) {  // missing 3,4 and 7,8,9; 11 repeated
    arm_state_t m{};
    m.utime = seq * 2000;
    m.seq = seq;
    const auto bytes = encode(m);
    stats.add("ARM_STATE", 1000 + seq * 2000, bytes.data(), bytes.size());
  }
  const auto& c = stats.channels().at("ARM_STATE");
  EXPECT_EQ(c.count, 8u);
  EXPECT_EQ(c.gaps, 5u);
  ASSERT_EQ(c.gap_list.size(), 2u);
  EXPECT_EQ(c.gap_list[0].after_seq, 2);
  EXPECT_EQ(c.gap_list[0].missing, 2);
  EXPECT_EQ(c.gap_list[1].after_seq, 6);
  EXPECT_EQ(c.gap_list[1].missing, 3);
  EXPECT_EQ(c.seq_resets, 1u);
  EXPECT_EQ(c.type, "arm_state_t");
  EXPECT_NEAR(c.rate_hz(), 7.0 / 0.022, 1e-9);
}

TEST(LogStats, RatesAndDurationInMessageTimeWhenReceivedFaster) {
  // A lockstep simulation: 500 Hz of message time received four times faster.
  recorder::LogStats stats;
  for (std::int64_t seq = 0; seq <= 100; ++seq) {
    arm_state_t m{};
    m.utime = 5'000'000 + seq * 2000;
    m.seq = seq;
    const auto bytes = encode(m);
    stats.add("ARM_STATE", 1'000'000 + seq * 500, bytes.data(), bytes.size());
  }
  session_t session{};  // the recorder stamps its ZIMP_SESSION with the wall clock
  session.utime = 1'765'000'000'000'000;
  session.n_configs = 0;
  session.n_builds = 0;
  const auto session_bytes = encode(session);
  stats.add("ZIMP_SESSION", 999'000, session_bytes.data(), session_bytes.size());
  const std::vector<std::uint8_t> raw(12, 0x5a);  // not a zimp message: receive time only
  stats.add("RAW", 1'000'000, raw.data(), raw.size());
  stats.add("RAW", 1'010'000, raw.data(), raw.size());
  const auto& arm = stats.channels().at("ARM_STATE");
  EXPECT_NEAR(arm.rate_hz(), 500.0, 1e-9);
  EXPECT_NEAR(arm.receive_rate_hz(), 2000.0, 1e-9);
  EXPECT_NEAR(stats.channels().at("RAW").rate_hz(), 100.0, 1e-9);
  EXPECT_NEAR(stats.duration_s(), 0.2, 1e-12);
  EXPECT_NEAR(stats.receive_duration_s(), 0.051, 1e-12);
  const auto j = stats.channels_json();
  EXPECT_EQ(j["ARM_STATE"]["time_base"], "message_utime");
  EXPECT_EQ(j["RAW"]["time_base"], "receive_time");
}

TEST(LogTools, MergeOrdersByUtimeAndKeepsSessionFirst) {
  const std::string dir = scratch_dir("log_merge");
  auto make = [](const std::string& path, std::vector<std::int64_t> utimes, const std::string& channel) {
    recorder::LogWriter w(path);
    session_t s{};
    const auto sb = encode(s);
    w.write(0, recorder::kSessionChannel, sb.data(), sb.size());
    std::int64_t seq = 0;
    for (auto u : utimes) {
      arm_state_t m{};
      m.utime = u;
      m.seq = seq++;
      const auto b = encode(m);
      w.write(u + 7, channel, b.data(), b.size());
    }
  };
  make(dir + "/a.lcmlog", {10, 30, 50}, "A");
  make(dir + "/b.lcmlog", {20, 40, 60}, "B");
  const auto r = recorder::merge_logs({dir + "/a.lcmlog", dir + "/b.lcmlog"}, dir + "/m.lcmlog.zst");
  EXPECT_EQ(r.events_out, 8u);
  const auto got = read_all(dir + "/m.lcmlog.zst");
  ASSERT_EQ(got.size(), 8u);
  EXPECT_EQ(got[0].channel, "ZIMP_SESSION");
  EXPECT_EQ(got[1].channel, "ZIMP_SESSION");
  std::vector<std::string> order;
  for (std::size_t i = 2; i < got.size(); ++i) order.push_back(got[i].channel);
  EXPECT_EQ(order, (std::vector<std::string>{"A", "B", "A", "B", "A", "B"}));
}

}  // namespace
}  // namespace zimp::test
