// The count-safe decoder over every zimp type: intact messages decode, truncated ones never do,
// and no overwritten word anywhere in a message makes the decode allocate for it or throw.
#include <gtest/gtest.h>

#include <vector>

#include "fill_messages.hpp"
#include "zimp/checked_subscription.hpp"
#include "zimp/lcm_schema.hpp"
#include "zimp/safe_decode.hpp"

namespace zimp::test {
namespace {

template <typename T>
std::vector<std::uint8_t> encode(const T& m) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

void put_be32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}

template <typename T>
void expect_safe(const T& message) {
  SCOPED_TRACE(T::getTypeName());
  const auto bytes = encode(message);
  // The schema walk agrees with the generated code on the size of every type.
  EXPECT_EQ(zimp_schemas().encoded_size(T::getTypeName(), bytes.data(), bytes.size()), bytes.size());
  T out;
  ASSERT_TRUE(safe_decode(bytes.data(), bytes.size(), out));
  EXPECT_EQ(encode(out), bytes);

  for (std::size_t n = 0; n < bytes.size(); ++n) EXPECT_FALSE(safe_decode(bytes.data(), n, out)) << "truncated to " << n;
  auto longer = bytes;
  longer.push_back(0);
  EXPECT_FALSE(safe_decode(longer.data(), longer.size(), out));

  // Overwrite every 4-byte window with a huge, a negative and a zero count: whatever it hits
  // (a count, a string length, the middle of a double) the decode refuses or reads exactly the
  // bytes there are, and never throws (under ASan it would abort on a giant allocation).
  for (std::uint32_t word : {0x5a5a5a5au, 0xffffffffu, 0x7fffffffu, 0u}) {
    for (std::size_t at = 8; at + 4 <= bytes.size(); ++at) {
      auto damaged = bytes;
      put_be32(damaged, at, word);
      T d;
      bool ok = false;
      EXPECT_NO_THROW(ok = safe_decode(damaged.data(), damaged.size(), d)) << "word at " << at;
      if (ok) {
        EXPECT_EQ(static_cast<std::size_t>(d.getEncodedSize()), damaged.size());
      }
    }
  }
}

TEST(SafeDecode, EveryTypeDecodesIntactAndRefusesDamage) {
  expect_safe(make_session());
  expect_safe(make_aliengo_state());
  expect_safe(make_arm_state());
  expect_safe(make_aliengo_command());
  expect_safe(make_plan());
  expect_safe(make_wrench());
  expect_safe(make_gait());
  expect_safe(make_teleop());
  expect_safe(make_terrain());
  expect_safe(make_event());
  expect_safe(make_sim_truth());
}

TEST(SafeDecode, AnOverwrittenTrailingCountIsRefused) {
  auto b = encode(make_aliengo_state());
  aliengo_state_t empty = make_aliengo_state();
  empty.inputs.clear();
  empty.n_inputs = 0;
  const std::size_t n_inputs_at = encode(empty).size() - 4;  // inputs is the last member
  put_be32(b, n_inputs_at, 0x5a5a5a5au);
  aliengo_state_t out;
  EXPECT_FALSE(safe_decode(b.data(), b.size(), out));
}

TEST(SafeDecode, AZeroStringLengthIsRefused) {
  // LCM counts a string's NUL in its length, and the generated decode assigns length - 1
  // characters: a length of 0 would ask std::string for SIZE_MAX of them.
  event_t e{};
  e.source = "";  // first field after hash, utime and seq: length word 1, then the NUL
  auto b = encode(e);
  const std::size_t source_at = 8 + 8 + 8;
  put_be32(b, source_at, 0);
  b.erase(b.begin() + static_cast<std::ptrdiff_t>(source_at + 4));  // and no NUL
  event_t out;
  bool ok = true;
  EXPECT_NO_THROW(ok = safe_decode(b.data(), b.size(), out));
  EXPECT_FALSE(ok);
}

TEST(SafeDecode, AnotherTypesBytesAreRefused) {
  const auto b = encode(make_arm_state());
  wrench_t w;
  EXPECT_FALSE(safe_decode(b.data(), b.size(), w));
}

TEST(CheckedSubscription, IntactMessagesReachTheHandlerAndDamagedOnesAreCounted) {
  lcm::LCM lcm("memq://");  // in-process: publish() queues, handle() dispatches
  ASSERT_TRUE(lcm.good());
  std::vector<std::int64_t> seen;
  std::vector<std::size_t> refused_sizes;
  CheckedSubscription<aliengo_state_t> sub(
      lcm, "ALIENGO_STATE", [&](const lcm::ReceiveBuffer&, const aliengo_state_t& m) { seen.push_back(m.seq); },
      [&](const std::string&, std::size_t size) { refused_sizes.push_back(size); });

  auto intact = encode(make_aliengo_state());
  auto damaged = intact;
  aliengo_state_t empty = make_aliengo_state();
  empty.inputs.clear();
  empty.n_inputs = 0;
  put_be32(damaged, encode(empty).size() - 4, 0x5a5a5a5au);  // n_inputs: LCM's decode would resize to 1.5 G
  lcm.publish("ALIENGO_STATE", intact.data(), static_cast<unsigned>(intact.size()));
  lcm.publish("ALIENGO_STATE", damaged.data(), static_cast<unsigned>(damaged.size()));
  const auto arm = encode(make_arm_state());  // the wrong type on the channel
  lcm.publish("ALIENGO_STATE", arm.data(), static_cast<unsigned>(arm.size()));
  lcm.publish("ALIENGO_STATE", intact.data(), static_cast<unsigned>(intact.size()));
  for (int i = 0; i < 4; ++i) ASSERT_EQ(lcm.handleTimeout(100), 1);

  EXPECT_EQ(seen, (std::vector<std::int64_t>{7, 7}));
  EXPECT_EQ(refused_sizes, (std::vector<std::size_t>{damaged.size(), arm.size()}));
  EXPECT_EQ(sub.refused(), 2u);
}

TEST(LcmSchema, RefusesASizeThatNamesNoEarlierInteger) {
  using Files = std::vector<std::pair<std::string, std::string>>;
  auto parse = [](const std::string& text) { SchemaSet set(Files{{"t.lcm", text}}); };
  EXPECT_THROW(parse("package zimp; struct bad_t { double v[n]; int32_t n; }"), std::runtime_error);
  EXPECT_THROW(parse("package zimp; struct bad_t { nothing_t x; }"), std::runtime_error);
  EXPECT_NO_THROW(parse("package zimp; struct ok_t { int16_t n; string s[n]; }"));
}

}  // namespace
}  // namespace zimp::test
