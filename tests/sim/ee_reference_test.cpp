// The scenario's end-effector reference (sim/ee_reference.hpp): the paths as the file describes
// them, their rates the derivatives of their offsets, and a bad one refused naming the field.
#include <gtest/gtest.h>

#include "zimp/core/config.hpp"
#include "zimp/sim/ee_reference.hpp"

namespace zimp::sim {
namespace {

EeReferenceSpec parse(const std::string& yaml) { return parse_ee_reference(ConfigReader("{" + yaml + "}", "s.yaml")); }

// The rate is the offset's derivative (central differences) at a few times.
void expect_rate_is_derivative(const EeReferenceSpec& s) {
  for (double t : {s.start_s + 0.3, s.start_s + 1.7, s.start_s + 6.1}) {
    const Vec3 fd = (ee_reference_at(s, t + 1e-6).offset - ee_reference_at(s, t - 1e-6).offset) / 2e-6;
    EXPECT_LT((fd - ee_reference_at(s, t).velocity).norm(), 1e-6) << t;
  }
}

TEST(EeReference, SineAlongItsAxisFromItsStart) {
  const EeReferenceSpec s = parse("type: sine, axis: y, amplitude: 0.1, frequency: 0.4, start: 3");
  EXPECT_EQ(ee_reference_at(s, 3.0).offset, Vec3::Zero());
  EXPECT_NEAR(ee_reference_at(s, 3.625).offset.y(), 0.1, 1e-12);  // a quarter period
  EXPECT_EQ(ee_reference_at(s, 3.625).offset.x(), 0.0);
  expect_rate_is_derivative(s);
}

TEST(EeReference, CircleAboutTheAnchorItsRadiusGrownOverTheFirstTurn) {
  const EeReferenceSpec s = parse("type: circle, plane: yz, radius: 0.1, frequency: 0.25, start: 1");
  EXPECT_LT(ee_reference_at(s, 1.0).offset.norm(), 1e-12);
  for (double t : {5.0, 6.3, 7.9}) {
    const Vec3 o = ee_reference_at(s, t).offset;
    EXPECT_NEAR(o.norm(), 0.1, 1e-12) << t;
    EXPECT_EQ(o.x(), 0.0);
  }
  EXPECT_NEAR(ee_reference_at(s, 3.0).offset.norm(), 0.05, 1e-12);  // half grown after half a turn
  expect_rate_is_derivative(s);
}

TEST(EeReference, TargetsEachHeldInOrderTheLastKept) {
  const EeReferenceSpec s = parse("type: targets, points: [0, 0.05, 0, 0, 0, -0.05], hold_s: 2, start: 1");
  EXPECT_EQ(ee_reference_at(s, 2.9).offset, Vec3(0, 0.05, 0));
  EXPECT_EQ(ee_reference_at(s, 3.1).offset, Vec3(0, 0, -0.05));
  EXPECT_EQ(ee_reference_at(s, 30.0).offset, Vec3(0, 0, -0.05));
  EXPECT_EQ(ee_reference_at(s, 3.1).velocity, Vec3::Zero());
}

TEST(EeReference, BadReferencesNameTheField) {
  const auto error = [](const std::string& yaml) -> std::string {
    try {
      parse(yaml);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error("type: sine, axis: w, amplitude: 0.1, frequency: 0.4, start: 3").find("axis"), std::string::npos);
  EXPECT_NE(error("type: circle, plane: yy, radius: 0.1, frequency: 0.25, start: 1").find("plane"), std::string::npos);
  EXPECT_NE(error("type: targets, points: [0, 0.05], hold_s: 2, start: 1").find("points"), std::string::npos);
  EXPECT_NE(error("type: spiral, start: 1").find("unknown end-effector reference 'spiral'"), std::string::npos);
  EXPECT_NE(error("type: sine, axis: y, amplitude: -0.1, frequency: 0.4, start: 3").find("amplitude"), std::string::npos);
}

}  // namespace
}  // namespace zimp::sim
