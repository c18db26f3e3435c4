// Overwritten array counts never allocate: the message is refused instead.
#include <gtest/gtest.h>

#include <vector>

#include "session_builder.hpp"
#include "zimp/checks/safe_decode.hpp"

namespace zimp::checks {
namespace {

template <typename T>
std::vector<uint8_t> encode(const T& m) {
  std::vector<uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

// Sets the big-endian int32 at `offset` to 0x5a5a5a5a (what a run of 'Z' bytes would leave).
void smash(std::vector<uint8_t>& b, std::size_t offset) {
  for (std::size_t i = 0; i < 4; ++i) b[offset + i] = 0x5a;
}

TEST(SafeDecode, IntactMessagesDecode) {
  aliengo_state_t s = test::standing_state(test::test_robot(), 3);
  s.inputs = {input_ref_t{"ALIENGO_COMMAND", 2, 5}};
  s.n_inputs = 1;
  aliengo_state_t out;
  const auto b = encode(s);
  ASSERT_TRUE(safe_decode(b.data(), b.size(), out));
  EXPECT_EQ(out.seq, 3);
  ASSERT_EQ(out.inputs.size(), 1u);
  const std::array<Vec3, kNumLegs> grf = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  plan_t p;
  const auto pb = encode(test::plan_at(7, 1, grf, 0.1, 7));
  EXPECT_TRUE(safe_decode(pb.data(), pb.size(), p));
  event_t e{};
  e.kind = "fall";
  event_t eo;
  const auto eb = encode(e);
  EXPECT_TRUE(safe_decode(eb.data(), eb.size(), eo));
  EXPECT_EQ(eo.kind, "fall");
}

TEST(SafeDecode, HugeCountsAndTruncationAreRefused) {
  aliengo_state_t s = test::standing_state(test::test_robot(), 0);
  auto b = encode(s);
  aliengo_state_t out;
  EXPECT_FALSE(safe_decode(b.data(), b.size() - 1, out));  // truncated
  smash(b, b.size() - 4);                                    // n_inputs
  EXPECT_FALSE(safe_decode(b.data(), b.size(), out));

  const std::array<Vec3, kNumLegs> grf = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  auto pb = encode(test::plan_at(7, 1, grf, 0.1, 7));
  const std::size_t n_nodes_at = 8 + 8 + 8 + 1 + 4 + std::string("test").size() + 1 + 4 + 8 + 8;
  smash(pb, n_nodes_at);
  plan_t p;
  EXPECT_FALSE(safe_decode(pb.data(), pb.size(), p));
}

}  // namespace
}  // namespace zimp::checks
