// Every zimp type survives encode/decode unchanged, and a damaged buffer is refused.
#include <gtest/gtest.h>

#include <vector>

#include "fill_messages.hpp"

namespace {

template <typename Msg>
std::vector<uint8_t> encode(const Msg& m) {
  std::vector<uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  return buf;
}

template <typename Msg>
Msg roundtrip(const Msg& original) {
  const std::vector<uint8_t> bytes = encode(original);
  Msg decoded{};
  EXPECT_EQ(decoded.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  EXPECT_EQ(encode(decoded), bytes) << "re-encoding differs";
  // A buffer cut short must be rejected, never read past its end.
  Msg partial{};
  EXPECT_LT(partial.decode(bytes.data(), 0, static_cast<int>(bytes.size()) - 1), 0);
  return decoded;
}

using namespace zimp;
using namespace zimp::test;

TEST(LcmRoundTrip, Session) {
  const auto d = roundtrip(make_session());
  EXPECT_EQ(d.session_id, "2026-12-13T13-40-00-sim-1");
  ASSERT_EQ(d.builds.size(), 2u);
  EXPECT_EQ(d.builds[1].binary, "zimp-sim");
  EXPECT_EQ(d.configs[0].text, "arm:\n  mass: 1.5\n");
  EXPECT_TRUE(d.channel_regex_inverted);
}

TEST(LcmRoundTrip, AliengoState) {
  const auto d = roundtrip(make_aliengo_state());
  EXPECT_EQ(d.base_source, int8_t{aliengo_state_t::BASE_FROM_ESTIMATOR});  // LCM 1.3 constants are not inline: copy
  EXPECT_DOUBLE_EQ(d.q[11], value_at(35));
  EXPECT_TRUE(d.foot_contact[2]);
  EXPECT_FALSE(d.foot_contact[1]);
  ASSERT_EQ(d.inputs.size(), 2u);
  EXPECT_EQ(d.inputs[1].channel, "ARM_STATE");
}

TEST(LcmRoundTrip, ArmState) { EXPECT_DOUBLE_EQ(roundtrip(make_arm_state()).dq[2], value_at(7)); }

TEST(LcmRoundTrip, AliengoCommand) {
  const auto d = roundtrip(make_aliengo_command());
  EXPECT_EQ(d.mode, int8_t{aliengo_command_t::MODE_WALK});
  EXPECT_DOUBLE_EQ(d.tau_ff[0], value_at(48));
}

TEST(LcmRoundTrip, Plan) {
  const auto d = roundtrip(make_plan());
  ASSERT_EQ(d.grf.size(), 3u);
  EXPECT_EQ(d.contact[2][1], 0);
  EXPECT_DOUBLE_EQ(d.margin[2], 0.03);
  EXPECT_EQ(d.solver, "ipopt");
}

TEST(LcmRoundTrip, Wrench) { EXPECT_DOUBLE_EQ(roundtrip(make_wrench()).covariance[5][5], value_at(55)); }

TEST(LcmRoundTrip, Gait) {
  const auto d = roundtrip(make_gait());
  EXPECT_EQ(d.gait, "back_diagonal_crawl");
  EXPECT_DOUBLE_EQ(d.footholds[3][2], value_at(11));
}

TEST(LcmRoundTrip, Teleop) { EXPECT_TRUE(roundtrip(make_teleop()).ee_reference_active); }

TEST(LcmRoundTrip, Terrain) {
  const auto d = roundtrip(make_terrain());
  EXPECT_EQ(d.octree, (std::vector<uint8_t>{0, 1, 2, 127, 128, 42}));
}

TEST(LcmRoundTrip, Event) { EXPECT_EQ(roundtrip(make_event()).kind, "disturbance_start"); }

TEST(LcmRoundTrip, SimTruth) { EXPECT_DOUBLE_EQ(roundtrip(make_sim_truth()).total_mass, 28.64); }

}  // namespace
