// What replay reads of a message without decoding it (replay/src/wire.hpp): utime, seq, the inputs
// it names and an event's source, read off the wire through the schema, are the generated
// decode's, for every channel's type; bytes that are not one intact message give nothing.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "wire.hpp"
#include "zimp/channels.hpp"

namespace {

using zimp::input_ref_t;
using zimp::replay::decode_header;
using zimp::replay::utime_seq;

template <typename T>
std::vector<std::uint8_t> encode(const T& m) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

std::vector<input_ref_t> refs() {
  input_ref_t a, b;
  a.channel = "ALIENGO_STATE";
  a.seq = 41;
  a.utime = 82'000;
  b.channel = "A_CHANNEL_NAME_LONGER_THAN_SSO";  // a string that lives on the heap
  b.seq = -3;
  b.utime = 1LL << 40;
  return {a, b};
}

template <typename T>
T with_header(std::int64_t utime, std::int64_t seq) {
  T m{};
  m.utime = utime;
  m.seq = seq;
  if constexpr (requires { m.inputs; }) {
    m.inputs = refs();
    m.n_inputs = static_cast<std::int32_t>(m.inputs.size());
  }
  if constexpr (requires { m.source; }) {
    if constexpr (std::is_same_v<decltype(m.source), std::string>) m.source = "zimp-controller";
  }
  return m;
}

template <typename T>
void expect_header_read_off_the_wire(const char* channel) {
  SCOPED_TRACE(channel);
  const T m = with_header<T>(123'456'789, 77);
  std::vector<std::uint8_t> bytes = encode(m);
  const auto h = decode_header(channel, bytes.data(), bytes.size());
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->utime, m.utime);
  EXPECT_EQ(h->seq, m.seq);
  if constexpr (requires { m.inputs; }) {
    ASSERT_EQ(h->inputs.size(), m.inputs.size());
    for (std::size_t i = 0; i < m.inputs.size(); ++i) {
      EXPECT_EQ(h->inputs[i].channel, m.inputs[i].channel);
      EXPECT_EQ(h->inputs[i].seq, m.inputs[i].seq);
      EXPECT_EQ(h->inputs[i].utime, m.inputs[i].utime);
    }
  } else {
    EXPECT_TRUE(h->inputs.empty());
  }
  if constexpr (requires { m.source; }) {
    if constexpr (std::is_same_v<decltype(m.source), std::string>) {
      EXPECT_EQ(h->source, m.source);
    }
  }
  const auto us = utime_seq(channel, bytes.data(), bytes.size());
  ASSERT_TRUE(us.has_value());
  EXPECT_EQ(us->utime, m.utime);
  EXPECT_EQ(us->seq, m.seq);

  // Not one intact message: one byte short, one byte too many, another type's hash.
  EXPECT_FALSE(decode_header(channel, bytes.data(), bytes.size() - 1).has_value());
  EXPECT_FALSE(utime_seq(channel, bytes.data(), bytes.size() - 1).has_value());
  std::vector<std::uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_FALSE(decode_header(channel, longer.data(), longer.size()).has_value());
  bytes[7] ^= 1;
  EXPECT_FALSE(decode_header(channel, bytes.data(), bytes.size()).has_value());
}

TEST(ReplayWire, HeaderOffTheWireIsTheGeneratedDecodesForEveryChannel) {
#define ZIMP_WIRE_TEST(ch, T) expect_header_read_off_the_wire<T>(ch);
  ZIMP_FOR_EACH_CHANNEL(ZIMP_WIRE_TEST)
#undef ZIMP_WIRE_TEST
}

TEST(ReplayWire, AnOverwrittenInputCountIsNotAMessage) {
  zimp::aliengo_command_t c = with_header<zimp::aliengo_command_t>(1, 2);
  c.n_inputs = 2;
  std::vector<std::uint8_t> bytes = encode(c);
  // n_inputs is the int32 just before the first input's channel length (13 + NUL = 14).
  for (std::size_t at = 8; at + 8 <= bytes.size(); ++at) {
    if (bytes[at] == 0 && bytes[at + 1] == 0 && bytes[at + 2] == 0 && bytes[at + 3] == 2 && bytes[at + 7] == 14) {
      bytes[at + 3] = 200;  // far more inputs than the bytes hold
      EXPECT_FALSE(decode_header(zimp::channel::kAliengoCommand, bytes.data(), bytes.size()).has_value());
      return;
    }
  }
  FAIL() << "n_inputs not found in the encoded command";
}

}  // namespace
