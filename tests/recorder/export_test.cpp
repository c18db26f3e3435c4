// zimp log export: the schema-driven decoder reads every field of every zimp type, and the
// CSV has one column per field.
#include <gtest/gtest.h>

#include "../cli/run_command.hpp"
#include "../lcmtypes/fill_messages.hpp"
#include "log_fixtures.hpp"
#include "zimp/lcm_schema.hpp"

namespace zimp::test {
namespace {

std::map<std::string, std::string> decoded(const std::string& type, const std::vector<std::uint8_t>& bytes) {
  std::map<std::string, std::string> out;
  for (auto& [k, v] : zimp_schemas().decode(type, bytes.data(), bytes.size())) out[k] = v;
  return out;
}

TEST(LcmSchema, DecodesEveryTypeToExactlyItsBytes) {
  // Each decode throws unless the schema walk consumes exactly the encoded bytes.
  EXPECT_NO_THROW(decoded("session_t", encode(make_session())));
  EXPECT_NO_THROW(decoded("aliengo_command_t", encode(make_aliengo_command())));
  EXPECT_NO_THROW(decoded("plan_t", encode(make_plan())));
  EXPECT_NO_THROW(decoded("wrench_t", encode(make_wrench())));
  EXPECT_NO_THROW(decoded("gait_t", encode(make_gait())));
  EXPECT_NO_THROW(decoded("teleop_t", encode(make_teleop())));
  EXPECT_NO_THROW(decoded("terrain_t", encode(make_terrain())));
  EXPECT_NO_THROW(decoded("event_t", encode(make_event())));
  EXPECT_NO_THROW(decoded("sim_truth_t", encode(make_sim_truth())));

  const aliengo_state_t s = make_aliengo_state();
  const auto f = decoded("aliengo_state_t", encode(s));
  EXPECT_EQ(f.at("utime"), "2000002");
  EXPECT_EQ(f.at("seq"), "7");
  EXPECT_EQ(std::stod(f.at("q[3]")), s.q[3]);
  EXPECT_EQ(std::stod(f.at("foot_force[2]")), s.foot_force[2]);
  EXPECT_EQ(f.at("foot_contact[2]"), "1");
  EXPECT_EQ(f.at("inputs[1].channel"), "ARM_STATE");
  EXPECT_EQ(f.at("inputs[1].seq"), "40");
  const auto w = decoded("wrench_t", encode(make_wrench()));
  EXPECT_TRUE(w.count("covariance[5][5]"));
  const auto ses = decoded("session_t", encode(make_session()));
  EXPECT_EQ(ses.at("builds[1].binary"), "zimp-sim");
  EXPECT_EQ(ses.at("configs[0].text"), "arm:\n  mass: 1.5\n");

  auto bytes = encode(make_arm_state());
  bytes.pop_back();
  EXPECT_THROW(decoded("arm_state_t", bytes), std::runtime_error);
}

TEST(LogExport, CsvHasOneColumnPerFieldAndOneRowPerMessage) {
  const std::string dir = scratch_dir("export_csv");
  write_log(dir + "/a.lcmlog", sample_events(40));
  const auto r = run_command(std::string(ZIMP_BINARY) + " log export " + dir + "/a.lcmlog --csv --channel ARM_STATE");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string header, line;
  std::getline(lines, header);
  EXPECT_EQ(header, "timestamp_us,utime,seq,q[0],q[1],q[2],dq[0],dq[1],dq[2]");
  int rows = 0;
  while (std::getline(lines, line)) {
    if (rows == 1) {
      EXPECT_EQ(line.rfind("1008000,5008000,1,0.4", 0), 0u) << line;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 10);
  const auto bad = run_command(std::string(ZIMP_BINARY) + " log export " + dir + "/a.lcmlog --csv --channel RAW_BYTES");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("RAW_BYTES: not a zimp type"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace zimp::test
