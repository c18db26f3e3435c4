// Damaged logs: truncated at random offsets, random bytes overwritten, a bad sync word, absurd
// length fields. The reader must read up to the damage, never crash (this test also runs under
// ASan + UBSan), and recover every event that the damage did not touch.
#include <gtest/gtest.h>

#include <set>

#include "../cli/run_command.hpp"
#include "log_fixtures.hpp"
#include "zimp/recorder/log_tools.hpp"

namespace zimp::test {
namespace {

constexpr int kEvents = 400;

struct Corrupted {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> ranges;  // [begin, end) overwritten
  bool touches(const SampleEvent& e) const {
    for (auto [b, x] : ranges) {
      if (b < e.end() && e.offset < x) return true;
    }
    return false;
  }
};

// Every event the damage did not touch is read back, byte for byte, at its offset.
void expect_untouched_recovered(const std::vector<SampleEvent>& events, const Corrupted& c, const std::vector<ReadEvent>& got) {
  std::map<std::uint64_t, const ReadEvent*> by_offset;
  for (const auto& g : got) by_offset[g.offset] = &g;
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (c.touches(events[i])) continue;
    auto it = by_offset.find(events[i].offset);
    ASSERT_NE(it, by_offset.end()) << "untouched event " << i << " at " << events[i].offset << " lost";
    EXPECT_TRUE(same(events[i], *it->second)) << "event " << i;
  }
}

TEST(Corruption, TruncatedAtRandomOffsetsReadsEveryCompleteEvent) {
  const std::string dir = scratch_dir("corrupt_trunc");
  const auto events = sample_events(kEvents);
  write_log(dir + "/full.lcmlog", events);
  const auto bytes = file_bytes(dir + "/full.lcmlog");
  std::mt19937 rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t cut = rng() % bytes.size();
    put_file_bytes(dir + "/cut.lcmlog", std::vector<char>(bytes.begin(), bytes.begin() + static_cast<long>(cut)));
    recorder::LogReader reader(dir + "/cut.lcmlog");
    const auto got = read_all(reader);
    std::size_t complete = 0;
    while (complete < events.size() && events[complete].end() <= cut) ++complete;
    ASSERT_EQ(got.size(), complete) << "cut at " << cut;
    for (std::size_t i = 0; i < complete; ++i) ASSERT_TRUE(same(events[i], got[i])) << "cut " << cut << " event " << i;
    const std::uint64_t last_end = complete ? events[complete - 1].end() : 0;
    EXPECT_EQ(reader.damaged_bytes(), cut - last_end) << "cut at " << cut;
  }
}

TEST(Corruption, TruncatedCompressedLogReadsAPrefixAndSaysSo) {
  const std::string dir = scratch_dir("corrupt_trunc_zst");
  const auto events = sample_events(kEvents);
  write_log(dir + "/full.lcmlog.zst", events, true);
  const auto bytes = file_bytes(dir + "/full.lcmlog.zst");
  std::mt19937 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const std::size_t cut = 4 + rng() % (bytes.size() - 4);
    put_file_bytes(dir + "/cut.lcmlog.zst", std::vector<char>(bytes.begin(), bytes.begin() + static_cast<long>(cut)));
    recorder::LogReader reader(dir + "/cut.lcmlog.zst");
    const auto got = read_all(reader);
    ASSERT_LT(got.size(), events.size());
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_TRUE(same(events[i], got[i])) << "cut " << cut << " event " << i;
    EXPECT_GE(reader.damaged_range_count(), 1u) << "a cut zstd stream must be reported, cut " << cut;
  }
}

TEST(Corruption, OverwrittenBytesLoseOnlyTheEventsTheyTouch) {
  const std::string dir = scratch_dir("corrupt_overwrite");
  const auto events = sample_events(kEvents);
  write_log(dir + "/full.lcmlog", events);
  const auto bytes = file_bytes(dir + "/full.lcmlog");
  std::mt19937 rng(3);
  for (int trial = 0; trial < 40; ++trial) {
    auto damaged = bytes;
    Corrupted c;
    const int hits = 1 + static_cast<int>(rng() % 6);
    for (int h = 0; h < hits; ++h) {
      const std::size_t at = rng() % damaged.size();
      const std::size_t len = std::min<std::size_t>(1 + rng() % 24, damaged.size() - at);
      for (std::size_t k = 0; k < len; ++k) damaged[at + k] = static_cast<char>(rng());
      c.ranges.push_back({at, at + len});
    }
    put_file_bytes(dir + "/bad.lcmlog", damaged);
    const auto got = read_all(dir + "/bad.lcmlog");
    expect_untouched_recovered(events, c, got);
    if (testing::Test::HasFailure()) {
      ADD_FAILURE() << "trial " << trial;
      return;
    }
    // repair writes them into a log with no damage at all
    const auto r = recorder::repair_log(dir + "/bad.lcmlog", dir + "/fixed.lcmlog");
    EXPECT_EQ(r.events_out, got.size());
    recorder::LogReader fixed(dir + "/fixed.lcmlog");
    EXPECT_EQ(read_all(fixed).size(), got.size());
    EXPECT_EQ(fixed.damaged_bytes(), 0u);
  }
}

void patch_be32(std::vector<char>& bytes, std::uint64_t at, std::uint32_t v) {
  recorder::store_be32(reinterpret_cast<std::uint8_t*>(bytes.data() + at), v);
}

TEST(Corruption, BadSyncWordMidFileLosesOneEvent) {
  const std::string dir = scratch_dir("corrupt_sync");
  const auto events = sample_events(kEvents);
  write_log(dir + "/full.lcmlog", events);
  for (int victim : {0, 1, 2, 3, 201, 202, 203, kEvents - 1}) {  // every kind of payload, both ends
    auto bytes = file_bytes(dir + "/full.lcmlog");
    patch_be32(bytes, events[victim].offset, 0xDEADBEEF);
    put_file_bytes(dir + "/bad.lcmlog", bytes);
    recorder::LogReader reader(dir + "/bad.lcmlog");
    const auto got = read_all(reader);
    ASSERT_EQ(got.size(), events.size() - 1) << "victim " << victim;
    expect_untouched_recovered(events, Corrupted{{{events[victim].offset, events[victim].offset + 4}}}, got);
    ASSERT_EQ(reader.damaged_ranges().size(), 1u);
    EXPECT_EQ(reader.damaged_ranges()[0].begin, events[victim].offset);
    EXPECT_EQ(reader.damaged_ranges()[0].end, events[victim].end());
    EXPECT_EQ(reader.damaged_ranges()[0].reason, "bad sync word");
  }
}

TEST(Corruption, AbsurdLengthFieldsLoseOnlyThatEvent) {
  const std::string dir = scratch_dir("corrupt_length");
  const auto events = sample_events(kEvents);
  write_log(dir + "/full.lcmlog", events);
  for (int victim : {0, 100, 101, 102, 103, kEvents - 1}) {
    const auto& e = events[victim];
    const std::uint32_t real = static_cast<std::uint32_t>(e.data.size());
    for (std::uint32_t bad : {0x7FFFFFFFu, 0xFFFFFFFFu, real + 50, real + 1, real > 8 ? real - 8 : 1u}) {
      auto bytes = file_bytes(dir + "/full.lcmlog");
      patch_be32(bytes, e.offset + 24, bad);
      put_file_bytes(dir + "/bad.lcmlog", bytes);
      recorder::LogReader reader(dir + "/bad.lcmlog");
      const auto got = read_all(reader);
      expect_untouched_recovered(events, Corrupted{{{e.offset + 24, e.offset + 28}}}, got);
      EXPECT_GE(reader.damaged_bytes(), 1u) << "victim " << victim << " length " << bad;
    }
    // An absurd channel length too.
    auto bytes = file_bytes(dir + "/full.lcmlog");
    patch_be32(bytes, e.offset + 20, 0x40000000u);
    put_file_bytes(dir + "/bad.lcmlog", bytes);
    const auto got = read_all(dir + "/bad.lcmlog");
    EXPECT_EQ(got.size(), events.size() - 1);
  }
}

// A long run of one byte (0x5a) overwrites array counts with huge values: LCM's decode would
// allocate for them before checking the bytes; the reader must treat that as damage, not throw.
TEST(Corruption, OverwrittenCountsNeverThrow) {
  const std::string dir = scratch_dir("corrupt_counts");
  const auto events = sample_events(kEvents);
  write_log(dir + "/full.lcmlog", events);
  auto bytes = file_bytes(dir + "/full.lcmlog");
  const std::size_t at = bytes.size() / 2;
  const std::size_t len = std::min<std::size_t>(3000, bytes.size() - at);
  for (std::size_t k = 0; k < len; ++k) bytes[at + k] = 0x5a;
  put_file_bytes(dir + "/bad.lcmlog", bytes);
  recorder::LogReader reader(dir + "/bad.lcmlog");
  std::vector<ReadEvent> got;
  EXPECT_NO_THROW(got = read_all(reader));
  EXPECT_LT(got.size(), events.size());
  EXPECT_GE(reader.damaged_bytes(), len);
  Corrupted c;
  c.ranges.push_back({at, at + len});
  expect_untouched_recovered(events, c, got);
}

TEST(Corruption, GarbageAndEmptyFilesAreReadWithoutEvents) {
  const std::string dir = scratch_dir("corrupt_garbage");
  std::mt19937 rng(5);
  std::vector<char> garbage(100000);
  for (auto& b : garbage) b = static_cast<char>(rng());
  put_file_bytes(dir + "/garbage.lcmlog", garbage);
  recorder::LogReader reader(dir + "/garbage.lcmlog");
  EXPECT_TRUE(read_all(reader).empty());
  EXPECT_EQ(reader.damaged_bytes(), garbage.size());
  put_file_bytes(dir + "/empty.lcmlog", {});
  recorder::LogReader empty(dir + "/empty.lcmlog");
  EXPECT_EQ(empty.next(), nullptr);
  EXPECT_EQ(empty.damaged_bytes(), 0u);
}

}  // namespace
}  // namespace zimp::test
