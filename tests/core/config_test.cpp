// Configs parse, and every bad one is refused with the file and the field named.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "test_configs.hpp"

namespace zimp {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Config, StockRobotHasTheReferenceFacts) {
  const RobotParams r = test::stock_robot();
  EXPECT_NEAR(r.total_mass(), 24.638, 1e-9);
  EXPECT_DOUBLE_EQ(r.torque_limit[2], 44.4);
  EXPECT_TRUE(r.hip_position[static_cast<int>(Leg::RL)].isApprox(Vec3(-0.2399, 0.051, 0)));
}

TEST(Config, StockArmAndGaits) {
  const ArmParams a = test::stock_arm();
  EXPECT_DOUBLE_EQ(a.mass(), 0.554 + 0.554 + 0.2);  // the lab's released links
  EXPECT_DOUBLE_EQ(test::rod_arm().mass(), 1.5);
  ASSERT_FALSE(a.spring_sets.empty());
  EXPECT_TRUE(a.spring_sets[0].stiffness.isApprox(Vec3(5, 15, 5)));
  EXPECT_TRUE(a.spring_sets[0].damping_cd.isApprox(Vec3(2.7, 2.7, 2.7)));
  const GaitParams g = parse_gait_config(test::read_file(test::stock_config_path("gait_circular_crawl_df08.yaml")), "g.yaml");
  EXPECT_EQ(g.type, GaitType::CircularCrawl);
  EXPECT_DOUBLE_EQ(g.duty_factor, 0.8);
}

// The lab's arm: the links written out (core/README.md "The lab's arm"), link 1's inertia turned
// 45 degrees about y from its principal axes.
TEST(Config, LabArmWithItsLinksWrittenOut) {
  const ArmParams a = test::stock_arm();
  EXPECT_DOUBLE_EQ(a.link0.mass, 0.554);
  EXPECT_TRUE(a.pitch_offset.isApprox(Vec3(0.0598, 0, 0.034)));
  EXPECT_TRUE(a.payload_offset.isApprox(Vec3(0.04, 0, -0.25)));
  const double c = std::cos(M_PI / 4), sn = std::sin(M_PI / 4);  // principal x and z axes turned about y
  EXPECT_NEAR(a.link1.inertia(0, 0), 4.57e-3 * c * c + 1.409e-3 * sn * sn, 1e-15);
  EXPECT_NEAR(a.link1.inertia(0, 2), (4.57e-3 - 1.409e-3) * -c * sn, 1e-15);
  EXPECT_DOUBLE_EQ(a.link1.inertia(1, 1), 3.831e-3);
  EXPECT_TRUE(a.link2.inertia.isDiagonal());
}

TEST(Config, LabArmOffsetsOutOfThePitchPlaneAndRodKeysAreRefused) {
  const std::string text = test::read_file(test::stock_config_path("arm.yaml"));
  std::string lateral = text;
  lateral.replace(lateral.find("ee_offset: [0.04, 0.0, -0.24]"), 29, "ee_offset: [0.04, 0.01, -0.24]");
  EXPECT_EQ(error_of([&] { parse_arm_config(lateral, "arm.yaml"); }),
            "arm.yaml: arm.ee_offset: must lie in the arm's pitch plane (y = 0)");
  std::string mixed = text;
  mixed.replace(mixed.find("  link_radius:"), 0, "  link2_length: 0.3\n");
  const std::string e = error_of([&] { parse_arm_config(mixed, "arm.yaml"); });
  EXPECT_NE(e.find("arm.link2_length: unknown key"), std::string::npos) << e;
}

// What `zimp analyze identify --write-arm` writes reads back as the same arm, number for number.
TEST(Config, ArmConfigYamlReadsBackAsTheSameArm) {
  for (const ArmParams& a : {test::rod_arm(), test::stock_arm()}) {
    const ArmParams b = parse_arm_config(arm_config_yaml(a), "written.yaml");
    EXPECT_EQ(b.mount, a.mount);
    EXPECT_EQ(b.pitch_offset, a.pitch_offset);
    EXPECT_EQ(b.elbow_offset, a.elbow_offset);
    EXPECT_EQ(b.ee_offset, a.ee_offset);
    EXPECT_EQ(b.payload_offset, a.payload_offset);
    for (const auto& [x, y] : {std::pair{&a.link0, &b.link0}, std::pair{&a.link1, &b.link1}, std::pair{&a.link2, &b.link2}}) {
      EXPECT_EQ(x->mass, y->mass);
      EXPECT_EQ(x->com, y->com);
      EXPECT_EQ(x->inertia, y->inertia);
    }
    EXPECT_EQ(b.link_radius, a.link_radius);
    EXPECT_EQ(b.nominal_ee, a.nominal_ee);
    EXPECT_EQ(b.joint_lower, a.joint_lower);
    EXPECT_EQ(b.joint_upper, a.joint_upper);
    ASSERT_EQ(b.spring_sets.size(), a.spring_sets.size());
    for (std::size_t k = 0; k < a.spring_sets.size(); ++k) {
      EXPECT_EQ(b.spring_sets[k].stiffness, a.spring_sets[k].stiffness);
      EXPECT_EQ(b.spring_sets[k].damping_ud, a.spring_sets[k].damping_ud);
      EXPECT_EQ(b.spring_sets[k].payload_max, a.spring_sets[k].payload_max);
    }
  }
}

TEST(Config, MalformedYamlNamesFileAndLine) {
  const std::string e = error_of([] { parse_arm_config("arm: [1, 2\n  mount: {", "bad.yaml"); });
  EXPECT_EQ(e.rfind("bad.yaml: (yaml): malformed YAML at line", 0), 0u) << e;
}

TEST(Config, MissingFieldIsNamedWithItsPath) {
  std::string text = test::read_file(test::stock_config_path("aliengo.yaml"));
  text.replace(text.find("    mass: 13.042\n"), 17, "");
  EXPECT_EQ(error_of([&] { parse_robot_config(text, "robot.yaml"); }), "robot.yaml: robot.trunk.mass: missing");
}

TEST(Config, NegativeStiffnessIsNamedWithItsIndex) {
  std::string text = test::read_file(test::stock_config_path("arm.yaml"));
  text.replace(text.find("[5.0, 15.0, 5.0]"), 16, "[5.0, -15.0, 5.0]");
  EXPECT_EQ(error_of([&] { parse_arm_config(text, "arm.yaml"); }), "arm.yaml: arm.spring_sets[0].stiffness[1]: must be > 0 (got -15)");
}

TEST(Config, NonFiniteAndNonNumericValuesAreRefused) {
  std::string text = test::read_file(test::stock_config_path("arm_rods.yaml"));
  std::string nan_text = text;
  nan_text.replace(nan_text.find("link1_length: 0.30"), 18, "link1_length: .nan");
  EXPECT_EQ(error_of([&] { parse_arm_config(nan_text, "arm_rods.yaml"); }), "arm_rods.yaml: arm.link1_length: must be finite (got .nan)");
  std::string word_text = text;
  word_text.replace(word_text.find("link1_mass: 0.75"), 16, "link1_mass: heavy");
  EXPECT_EQ(error_of([&] { parse_arm_config(word_text, "arm_rods.yaml"); }), "arm_rods.yaml: arm.link1_mass: expected a number, got 'heavy'");
  std::string lab_text = test::read_file(test::stock_config_path("arm.yaml"));
  lab_text.replace(lab_text.find("mass: 0.2,"), 10, "mass: .inf,");
  EXPECT_EQ(error_of([&] { parse_arm_config(lab_text, "arm.yaml"); }), "arm.yaml: arm.link2.mass: must be finite (got .inf)");
}

TEST(Config, UnknownGaitAndDutyFactorOutOfRange) {
  EXPECT_EQ(error_of([] { parse_gait_config("gait: {type: trot, step_frequency_hz: 1, duty_factor: 0.5, swing_apex_m: 0.1}", "g.yaml"); }),
            "g.yaml: gait.type: unknown gait 'trot' (expected stand, back_diagonal_crawl or circular_crawl)");
  EXPECT_EQ(error_of([] {
              parse_gait_config("gait: {type: stand, step_frequency_hz: 1, duty_factor: 1.2, swing_apex_m: 0.1}", "g.yaml");
            }),
            "g.yaml: gait.duty_factor: must be below 1");
}

// A key no parser asks about is an error naming the file, the key and the nearest known key;
// a misspelt required key is that error rather than "missing".
TEST(Config, UnknownKeysAreNamedWithTheNearestKnownOne) {
  const std::string gait = "gait: {type: stand, step_frequency_hz: 1, duty_factor: 0.5, swing_apex_m: 0.1";
  EXPECT_EQ(error_of([&] { parse_gait_config(gait + ", swing_apex: 0.1}", "g.yaml"); }),
            "g.yaml: gait.swing_apex: unknown key, did you mean swing_apex_m?");
  EXPECT_EQ(error_of([&] { parse_gait_config(gait + ", colour: red}", "g.yaml"); }),
            "g.yaml: gait.colour: unknown key (known here: duty_factor, step_frequency_hz, swing_apex_m, type)");
  EXPECT_EQ(error_of([&] { parse_gait_config(gait + "}\nextra: 1\n", "g.yaml"); }), "g.yaml: extra: unknown key (known here: gait)");
  EXPECT_EQ(error_of([] { parse_gait_config("gait: {type: stand, step_frequency_hz: 1, dutyfactor: 0.5, swing_apex_m: 0.1}", "g.yaml"); }),
            "g.yaml: gait.dutyfactor: unknown key, did you mean duty_factor?");
  // Nested mappings and list items of the robot and the arm.
  std::string robot = test::read_file(test::stock_config_path("aliengo.yaml"));
  robot.replace(robot.find("    height: 0.35"), 14, "    heigth: 0.35");
  EXPECT_EQ(error_of([&] { parse_robot_config(robot, "aliengo.yaml"); }),
            "aliengo.yaml: robot.standing.heigth: unknown key, did you mean height?");
  std::string arm = test::read_file(test::stock_config_path("arm.yaml"));
  arm.replace(arm.find("stiffness: [5.0, 15.0, 5.0]"), 9, "stifness");
  EXPECT_EQ(error_of([&] { parse_arm_config(arm, "arm.yaml"); }),
            "arm.yaml: arm.spring_sets[0].stifness: unknown key, did you mean stiffness?");
}

TEST(Config, NearestNameIsOnlyANearMiss) {
  EXPECT_EQ(nearest_name("regim", {"regime", "robot", "payload"}), "regime");
  EXPECT_EQ(nearest_name("Payload", {"regime", "payload"}), "payload");
  EXPECT_EQ(nearest_name("colour", {"regime", "payload"}), "");
}

}  // namespace
}  // namespace zimp
