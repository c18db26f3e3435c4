// Recorded against replayed outputs field by field, as `zimp replay` reports a divergence:
// bit for bit by default, within a rule's tolerance, ignored fields skipped, and variable-length
// arrays matched by column name.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "zimp/aliengo_command_t.hpp"
#include "zimp/replay/compare.hpp"

namespace {

using zimp::replay::Comparison;
using zimp::replay::compare_outputs;
using zimp::replay::FieldRule;
using zimp::replay::Output;

zimp::aliengo_command_t command(std::int64_t seq) {
  zimp::aliengo_command_t c{};
  c.utime = 1000 * seq;
  c.seq = seq;
  c.mode = zimp::aliengo_command_t::MODE_WALK;
  for (int j = 0; j < 12; ++j) {
    c.q_des[j] = 0.1 * j;
    c.kp[j] = 60.0;
    c.kd[j] = 2.0;
    c.tau_ff[j] = -1.5 + 0.25 * j;
  }
  c.n_inputs = 1;
  c.inputs.push_back({"ALIENGO_STATE", seq, 1000 * seq});
  return c;
}

Output output(const zimp::aliengo_command_t& c) {
  Output o;
  o.channel = "ALIENGO_COMMAND";
  o.bytes.resize(static_cast<std::size_t>(c.getEncodedSize()));
  c.encode(o.bytes.data(), 0, static_cast<int>(o.bytes.size()));
  o.utime = c.utime;
  o.seq = c.seq;
  return o;
}

Comparison compare_one(const zimp::aliengo_command_t& recorded, const zimp::aliengo_command_t& replayed,
                       const std::vector<FieldRule>& rules = {}) {
  return compare_outputs({output(recorded)}, {output(replayed)}, rules);
}

TEST(CompareOutputs, EqualMessagesHaveNoDifference) {
  const Comparison c = compare_one(command(3), command(3));
  EXPECT_EQ(c.compared, 1);
  EXPECT_EQ(c.differences, 0);
  EXPECT_FALSE(c.first);
}

TEST(CompareOutputs, OneBitOfADoubleIsADifferenceNamingTheElementAndBothValues) {
  auto replayed = command(3);
  replayed.tau_ff[5] = std::nextafter(replayed.tau_ff[5], 10.0);
  const Comparison c = compare_one(command(3), replayed);
  EXPECT_EQ(c.differences, 1);
  ASSERT_TRUE(c.first);
  EXPECT_EQ(c.first->field, "tau_ff[5]");
  EXPECT_EQ(c.first->recorded, "-0.25");
  EXPECT_EQ(c.first->replayed, "-0.24999999999999997");
  ASSERT_EQ(c.fields.size(), 1u);
  EXPECT_EQ(c.fields[0].field, "ALIENGO_COMMAND.tau_ff");
  EXPECT_DOUBLE_EQ(c.fields[0].max_abs, replayed.tau_ff[5] + 0.25);
}

TEST(CompareOutputs, NegativeZeroIsNotZero) {
  auto recorded = command(3), replayed = command(3);
  recorded.dq_des[0] = 0.0;
  replayed.dq_des[0] = -0.0;
  const Comparison c = compare_one(recorded, replayed);
  ASSERT_TRUE(c.first);
  EXPECT_EQ(c.first->field, "dq_des[0]");
  EXPECT_EQ(c.fields[0].max_abs, 0.0);
}

TEST(CompareOutputs, ANanWithTheSameBitsIsEqual) {
  auto recorded = command(3), replayed = command(3);
  recorded.dq_des[1] = replayed.dq_des[1] = std::numeric_limits<double>::quiet_NaN();
  replayed.kp[0] = 61.0;  // so the bytes differ and the fields are compared
  const Comparison c = compare_one(recorded, replayed);
  ASSERT_TRUE(c.first);
  EXPECT_EQ(c.first->field, "kp[0]");
  ASSERT_EQ(c.fields.size(), 1u);
}

TEST(CompareOutputs, ToleranceAndIgnoreRulesByFieldWithOrWithoutChannelAndIndex) {
  auto replayed = command(3);
  replayed.tau_ff[2] += 1e-9;
  replayed.kp[7] = 61.0;
  EXPECT_EQ(compare_one(command(3), replayed).differences, 1);
  FieldRule loose = zimp::replay::parse_tolerance("ALIENGO_COMMAND.tau_ff=1e-8");
  FieldRule ignore_kp{"kp[7]", true};
  EXPECT_EQ(compare_one(command(3), replayed, {loose, ignore_kp}).differences, 0);
  FieldRule tight = zimp::replay::parse_tolerance("tau_ff=1e-10");
  const Comparison c = compare_one(command(3), replayed, {loose, tight, ignore_kp});  // the last rule wins
  ASSERT_TRUE(c.first);
  EXPECT_EQ(c.first->field, "tau_ff[2]");
}

TEST(CompareOutputs, ALongerArrayIsMatchedByColumnAndItsExtraElementsAreAbsentOnTheOtherSide) {
  auto replayed = command(3);
  replayed.n_inputs = 2;
  replayed.inputs.push_back({"ZIMP_PLAN", 7, 2500});
  replayed.tau_ff[11] = 9.0;
  const Comparison c = compare_one(command(3), replayed);
  EXPECT_EQ(c.differences, 1);
  ASSERT_TRUE(c.first);
  EXPECT_EQ(c.first->field, "tau_ff[11]");  // field order: tau_ff comes before n_inputs and inputs
  EXPECT_EQ(c.first->recorded, "1.25");
  EXPECT_EQ(c.first->replayed, "9");
  std::vector<std::string> fields;
  for (const auto& f : c.fields) fields.push_back(f.field);
  EXPECT_EQ(fields, (std::vector<std::string>{"ALIENGO_COMMAND.inputs.channel", "ALIENGO_COMMAND.inputs.seq",
                                              "ALIENGO_COMMAND.inputs.utime", "ALIENGO_COMMAND.n_inputs",
                                              "ALIENGO_COMMAND.tau_ff"}));
  // The other way round: the recorded side has the element the replay lacks.
  const Comparison back = compare_one(replayed, command(3));
  ASSERT_TRUE(back.first);
  EXPECT_EQ(back.first->field, "tau_ff[11]");
  EXPECT_EQ(back.fields.size(), 5u);
}

TEST(CompareOutputs, AMissingOrExtraMessageIsADifference) {
  Comparison c = compare_outputs({output(command(1)), output(command(2))}, {output(command(1))}, {});
  EXPECT_EQ(c.compared, 2);
  EXPECT_EQ(c.differences, 1);
  ASSERT_TRUE(c.first);
  EXPECT_EQ(c.first->field, "(message)");
  EXPECT_EQ(c.first->seq, 2);
  c = compare_outputs({output(command(1))}, {output(command(1)), output(command(2))}, {});
  EXPECT_EQ(c.differences, 1);
  EXPECT_EQ(c.first->replayed, "present");
}

}  // namespace
