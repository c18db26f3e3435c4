// identify_arm against an arm whose springs, dampers and payload are known: the arm on a shaking
// base integrated here in momentum form (p = M dq, dp/dt = tau(q, dq, field) + h(q, dq)) by RK4,
// or stepped as the simulator's plant steps it (semi-implicit Euler, damping implicit).
#include <gtest/gtest.h>

#include <cmath>

#include "test_configs.hpp"
#include "zimp/core/arm_identification.hpp"
#include "zimp/core/arm_model.hpp"
#include "zimp/core/arm_modes.hpp"

namespace zimp {
namespace {

struct Truth {
  ArmJointSprings springs;
  double payload_kg = 0.0;
};

// Gravity and a base that sways as a crawl does: 0.5, 1 and 1.5 Hz along x, y and z.
Vec3 field_at(double t) {
  const double w = 2 * M_PI * 0.5;
  return Vec3(0.8 * std::sin(w * t) + 0.3 * std::sin(3 * w * t + 0.4), 0.9 * std::sin(w * t + 1.0),
              -kGravity + 0.6 * std::sin(2 * w * t + 0.2));
}

// How the base's motion reaches the arm and the IMU in `simulate`.
enum class BaseMotion {
  Smooth,  // field_at(t) throughout, each sample reading it at its own time
  // Held over each 2 ms tick at its value at the tick's start, as the legs' commands are, and each
  // sample reading the field of the tick that led to it (the simulator's plant: a state observed
  // after its step, under that step's command)
  HeldOverTicks,
  // Held as in HeldOverTicks, and the arm advanced by one semi-implicit Euler step a tick as
  // MuJoCo's Euler integrator does: (M + h C) dq' = M dq + h (tau(q, 0) + h_v(q, dq)), q' = q + h dq'.
  EulerSteps,
};

// RK4 in (q, p) at the robot's 2 ms tick for `seconds`, from the nominal pose at rest.
std::vector<ArmSample> simulate(const ArmParams& arm, const Truth& truth, const Vec3& q_start, double seconds,
                                BaseMotion motion = BaseMotion::Smooth) {
  double held_from = 0.0;  // the current tick's start, for HeldOverTicks
  const auto field = [&](double t) { return field_at(motion == BaseMotion::Smooth ? t : held_from); };
  const auto rates = [&](double t, const Vec3& q, const Vec3& p, Vec3& dq, Vec3& dp) {
    dq = arm_mass_matrix(arm, truth.payload_kg, q).ldlt().solve(p);
    dp = arm_spring_damper_torque(truth.springs, q, dq) + arm_gravity_torque(arm, truth.payload_kg, q, field(t)) +
         arm_momentum_velocity_term(arm, truth.payload_kg, q, dq);
  };
  const double dt = 0.002;
  // The velocity form's forces, M ddq = tau(q, 0) + h(q, dq) - (dM/dt) dq, all at the step's start.
  const auto euler_step = [&](const Vec3& q, const Vec3& dq, const Vec3& f) {
    const Mat3 m = arm_mass_matrix(arm, truth.payload_kg, q);
    const double e = 1e-6;
    const Mat3 m_dot = (arm_mass_matrix(arm, truth.payload_kg, q + e * dq) - arm_mass_matrix(arm, truth.payload_kg, q - e * dq)) / (2 * e);
    const Vec3 force = arm_spring_damper_torque(truth.springs, q, Vec3::Zero()) + arm_gravity_torque(arm, truth.payload_kg, q, f) +
                       arm_momentum_velocity_term(arm, truth.payload_kg, q, dq) - m_dot * dq;
    const Mat3 damped = m + dt * Mat3(truth.springs.damping.asDiagonal());
    return Vec3(damped.ldlt().solve(m * dq + dt * force));
  };
  Vec3 q = q_start, p = Vec3::Zero(), v = Vec3::Zero();
  std::vector<ArmSample> out;
  for (int k = 0; k * dt <= seconds; ++k) {
    const double t = k * dt;
    const Vec3 read = field(t);  // Held: the tick before's (the first: its own)
    held_from = t;
    if (motion == BaseMotion::EulerSteps) {
      out.push_back({t, q, v, -read, Vec3::Zero()});  // a base that does not turn: f = -field
      v = euler_step(q, v, field(t));
      q += dt * v;
      continue;
    }
    Vec3 dq, dp;
    rates(t, q, p, dq, dp);
    out.push_back({t, q, dq, -read, Vec3::Zero()});
    Vec3 q1, p1, q2, p2, q3, p3, dq2, dp2, dq3, dp3, dq4, dp4;
    rates(t + dt / 2, q + dt / 2 * dq, p + dt / 2 * dp, dq2, dp2);
    rates(t + dt / 2, q + dt / 2 * dq2, p + dt / 2 * dp2, dq3, dp3);
    rates(t + dt, q + dt * dq3, p + dt * dp3, dq4, dp4);
    q += dt / 6 * (dq + 2 * dq2 + 2 * dq3 + dq4);
    p += dt / 6 * (dp + 2 * dp2 + 2 * dp3 + dp4);
  }
  return out;
}

void expect_identified(const ArmParams& arm, ArmRegime regime, double payload, BaseMotion motion = BaseMotion::Smooth) {
  const ArmSetup setup = make_arm_setup(arm, payload, regime);
  const Truth truth{setup.springs, payload};
  const StepRule rule = motion == BaseMotion::Smooth          ? StepRule::Smooth
                        : motion == BaseMotion::HeldOverTicks ? StepRule::HeldBase
                                                              : StepRule::EulerStep;
  const auto id = identify_arm(arm, simulate(arm, truth, setup.q_nominal, 20.0, motion), 0.2, rule);
  ASSERT_TRUE(id);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(id->stiffness[j], truth.springs.stiffness[j], 1e-3 * truth.springs.stiffness[j]) << "joint " << j;
    EXPECT_NEAR(id->damping[j], truth.springs.damping[j], 1e-2 * truth.springs.damping[j] + 1e-3) << "joint " << j;
    EXPECT_NEAR(id->rest[j], truth.springs.rest[j], 1e-3) << "joint " << j;
  }
  EXPECT_NEAR(id->payload_kg, payload, 1e-3 * payload);
  EXPECT_LT(id->residual_rms, 1e-3 * id->momentum_rms);
}

TEST(ArmIdentification, RecoversSpringsDampersAndPayloadOfEachRegime) {
  for (const ArmRegime r : {ArmRegime::UD, ArmRegime::CD, ArmRegime::OD}) expect_identified(test::rod_arm(), r, 2.5);
}

TEST(ArmIdentification, RecoversTheLabArmAndAHeavierPayload) {
  expect_identified(test::stock_arm(), ArmRegime::CD, 2.0);
  expect_identified(test::rod_arm(), ArmRegime::UD, 5.0);
}

// A base motion held over each tick (how the legs are commanded) is read from the sample that
// closes the tick: exact to the same 0.1 %; the mean of both samples' readings is not.
TEST(ArmIdentification, AMotionHeldOverEachTickIsReadFromTheTicksClosingSample) {
  for (const ArmRegime r : {ArmRegime::UD, ArmRegime::OD}) expect_identified(test::stock_arm(), r, 2.5, BaseMotion::HeldOverTicks);
  const ArmSetup setup = make_arm_setup(test::stock_arm(), 2.5, ArmRegime::UD);
  const std::vector<ArmSample> held = simulate(test::stock_arm(), Truth{setup.springs, 2.5}, setup.q_nominal, 20.0, BaseMotion::HeldOverTicks);
  const auto end = identify_arm(test::stock_arm(), held, 0.2, StepRule::HeldBase);
  const auto mean = identify_arm(test::stock_arm(), held, 0.2, StepRule::Smooth);
  ASSERT_TRUE(end && mean);
  EXPECT_GT(std::abs(mean->payload_kg - 2.5), 5 * std::abs(end->payload_kg - 2.5));
}

// The simulator's plant, stepped by semi-implicit Euler: exact to the same 0.1 % with the Euler
// rule; the held-base rule (trapezoids of the joints' terms) misses the lightly damped arm's
// dampers by several times as much.
TEST(ArmIdentification, TheSimulatorsEulerStepIsIdentifiedByItsOwnRule) {
  for (const ArmRegime r : {ArmRegime::UD, ArmRegime::CD, ArmRegime::OD}) expect_identified(test::stock_arm(), r, 2.5, BaseMotion::EulerSteps);
  expect_identified(test::stock_arm(), ArmRegime::UD, 8.0, BaseMotion::EulerSteps);
  const ArmSetup setup = make_arm_setup(test::stock_arm(), 2.5, ArmRegime::UD);
  const std::vector<ArmSample> stepped = simulate(test::stock_arm(), Truth{setup.springs, 2.5}, setup.q_nominal, 20.0, BaseMotion::EulerSteps);
  const auto euler = identify_arm(test::stock_arm(), stepped, 0.2, StepRule::EulerStep);
  const auto held = identify_arm(test::stock_arm(), stepped, 0.2, StepRule::HeldBase);
  ASSERT_TRUE(euler && held);
  const double c = setup.springs.damping[0];
  EXPECT_GT(std::abs(held->damping[0] - c), 5 * std::abs(euler->damping[0] - c));
}

// A gap in the samples (a lost stretch of the log) ends the windows before it and starts new
// ones after it: no window spans it, and the fit stays as exact.
TEST(ArmIdentification, AGapInTheSamplesIsNotBridged) {
  const ArmSetup setup = make_arm_setup(test::stock_arm(), 2.5, ArmRegime::UD);
  std::vector<ArmSample> samples = simulate(test::stock_arm(), Truth{setup.springs, 2.5}, setup.q_nominal, 20.0, BaseMotion::EulerSteps);
  samples.erase(samples.begin() + 4000, samples.begin() + 4300);  // 0.6 s lost at 8 s
  const auto id = identify_arm(test::stock_arm(), samples, 0.2, StepRule::EulerStep);
  ASSERT_TRUE(id);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(id->stiffness[j], setup.springs.stiffness[j], 1e-3 * setup.springs.stiffness[j]) << "joint " << j;
    EXPECT_NEAR(id->damping[j], setup.springs.damping[j], 1e-2 * setup.springs.damping[j]) << "joint " << j;
  }
  EXPECT_NEAR(id->payload_kg, 2.5, 2.5e-3);
  // Bridged as one step, the lost 0.6 s would have been a momentum balance over a jump.
  std::vector<ArmSample> shifted = samples;
  for (std::size_t i = 4000; i < shifted.size(); ++i) shifted[i].t -= 0.6;  // the gap hidden
  const auto bridged = identify_arm(test::stock_arm(), shifted, 0.2, StepRule::EulerStep);
  ASSERT_TRUE(bridged);
  EXPECT_GT(std::abs(bridged->payload_kg - 2.5), 10 * std::abs(id->payload_kg - 2.5));
}

TEST(ArmIdentification, AnArmAtRestIsNotIdentifiable) {
  std::vector<ArmSample> still;
  for (int k = 0; k < 5000; ++k) still.push_back({0.002 * k, Vec3(0.0, -0.7, 1.8), Vec3::Zero(), Vec3(0, 0, kGravity), Vec3::Zero()});
  EXPECT_FALSE(identify_arm(test::rod_arm(), still, 0.2, StepRule::HeldBase));
  EXPECT_FALSE(identify_arm(test::rod_arm(), {}, 0.2, StepRule::HeldBase));
}

}  // namespace
}  // namespace zimp
