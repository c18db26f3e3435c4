// The end-effector wrench observer (controller/observer.hpp) on inputs whose answer is known: an
// arm held still by a force, an arm swinging under a force step (the arm's own equations of
// motion from core, integrated here), bad inputs, and its configuration.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "controller_fixtures.hpp"
#include "zimp/common/files.hpp"
#include "zimp/controller/node_config.hpp"
#include "zimp/controller/observer.hpp"
#include "zimp/core/arm_model.hpp"
#include "zimp/core/config.hpp"

namespace zimp::test {
namespace {

constexpr int64_t kTickUs = 2000;

controller::ObserverParams stock_observer(double payload = 2.0) {
  return controller::load_observer_params(stock_config("observer.yaml"), "", payload, "cd");
}

// A base at rest, yawed by `yaw` about world z: the IMU reads +g along base z.
aliengo_state_t resting_base(int64_t seq, double yaw) {
  aliengo_state_t s{};
  s.utime = seq * kTickUs;
  s.seq = seq;
  s.base_orientation[0] = std::cos(yaw / 2);
  s.base_orientation[3] = std::sin(yaw / 2);
  s.base_position[2] = 0.4;
  s.imu_accel[2] = kGravity;
  s.n_inputs = 0;
  return s;
}

arm_state_t arm_at(int64_t seq, const Vec3& q, const Vec3& dq) {
  arm_state_t a{};
  a.utime = seq * kTickUs;
  a.seq = seq;
  for (int i = 0; i < 3; ++i) {
    a.q[i] = q[i];
    a.dq[i] = dq[i];
  }
  return a;
}

Vec3 force_of(const wrench_t& w) { return {w.force[0], w.force[1], w.force[2]}; }

TEST(Observer, ForceThatHoldsTheArmStillIsFound) {
  const controller::ObserverParams p = stock_observer();
  // The arm held still away from its equilibrium: the holding force is what the springs and
  // gravity do not balance, tau_ext = J' F = -(tau_springs + tau_gravity).
  const Vec3 q = *arm_nominal_configuration(p.arm) + Vec3(0.1, -0.15, 0.2);
  const Vec3 tau = arm_spring_damper_torque(p.springs, q, Vec3::Zero()) + arm_gravity_torque(p.arm, p.payload_kg, q);
  const Vec3 f_base = -arm_ee_jacobian(p.arm, q).transpose().inverse() * tau;
  const double yaw = 0.7;
  const Vec3 f_world = Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * f_base;
  controller::ObserverState s;
  wrench_t last{};
  for (int64_t k = 0; k < 500; ++k) {  // 1 s: 40 time constants of the residual
    const aliengo_state_t base = resting_base(k, yaw);
    const arm_state_t arm = arm_at(k, q, Vec3::Zero());
    const controller::ObserverOutputs out = controller::observer_step(p, s, {&base, &arm});
    ASSERT_TRUE(out.wrench) << "tick " << k;
    EXPECT_TRUE(out.events.empty());
    last = *out.wrench;
  }
  // The damping of J^-T (0.005 m against the Jacobian's smallest singular value here, ~0.2 m)
  // shifts the answer by (0.005 / 0.2)^2, 0.06 %.
  EXPECT_LT((force_of(last) - f_world).norm(), 1e-3 * f_world.norm()) << force_of(last).transpose();
  EXPECT_EQ(last.n_inputs, 2);
  EXPECT_EQ(last.inputs[0].channel, "ALIENGO_STATE");
  EXPECT_EQ(last.inputs[1].channel, "ARM_STATE");
  EXPECT_EQ(last.utime, 499 * kTickUs);
}

// The arm's equations of motion on a fixed base (core's model): M ddq = tau - dM/dt dq + dL/dq.
Vec3 arm_acceleration(const controller::ObserverParams& p, const Vec3& q, const Vec3& dq, const Vec3& f_ee) {
  const Mat3 m = arm_mass_matrix(p.arm, p.payload_kg, q);
  constexpr double h = 1e-6;
  const Mat3 m_dot = (arm_mass_matrix(p.arm, p.payload_kg, q + h * dq) - arm_mass_matrix(p.arm, p.payload_kg, q - h * dq)) / (2 * h);
  const Vec3 tau = arm_spring_damper_torque(p.springs, q, dq) + arm_gravity_torque(p.arm, p.payload_kg, q) +
                   arm_momentum_velocity_term(p.arm, p.payload_kg, q, dq) + arm_ee_jacobian(p.arm, q).transpose() * f_ee;
  return m.ldlt().solve(tau - m_dot * dq);
}

TEST(Observer, TracksAForceStepOnASwingingArm) {
  const controller::ObserverParams p = stock_observer();
  // Released 0.15 rad off its equilibrium, the arm swings; at 0.5 s a force steps on.
  Vec3 q = *arm_nominal_configuration(p.arm) + Vec3(0.15, 0.1, -0.1);
  Vec3 dq = Vec3::Zero();
  const Vec3 step_force(6.0, -4.0, -10.0);
  controller::ObserverState s;
  double worst_after_settling = 0.0, largest_before = 0.0;
  for (int64_t k = 0; k < 750; ++k) {  // 1.5 s
    const double t = static_cast<double>(k) * 1e-6 * kTickUs;
    const Vec3 f = t >= 0.5 ? step_force : Vec3::Zero();
    const aliengo_state_t base = resting_base(k, 0.0);
    const arm_state_t arm = arm_at(k, q, dq);
    const controller::ObserverOutputs out = controller::observer_step(p, s, {&base, &arm});
    ASSERT_TRUE(out.wrench);
    const double error = (force_of(*out.wrench) - f).norm();
    if (t < 0.5) largest_before = std::max(largest_before, error);
    if (t >= 0.65) worst_after_settling = std::max(worst_after_settling, error);
    // RK4 over the tick in four steps (the plant between two encoder samples).
    const double dt = 0.25e-6 * kTickUs;
    for (int i = 0; i < 4; ++i) {
      const Vec3 a1 = arm_acceleration(p, q, dq, f);
      const Vec3 a2 = arm_acceleration(p, q + 0.5 * dt * dq, dq + 0.5 * dt * a1, f);
      const Vec3 a3 = arm_acceleration(p, q + 0.5 * dt * (dq + 0.5 * dt * a1), dq + 0.5 * dt * a2, f);
      const Vec3 a4 = arm_acceleration(p, q + dt * (dq + 0.5 * dt * a2), dq + dt * a3, f);
      q += dt * (dq + dt / 6 * (a1 + a2 + a3));
      dq += dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    }
  }
  // No force while it swings free, the step's force within 2 % once 6 time constants have passed:
  // what is left is the explicit integral over a 2 ms tick of an arm moving at ~1 rad/s.
  EXPECT_LT(largest_before, 0.02 * step_force.norm());
  EXPECT_LT(worst_after_settling, 0.02 * step_force.norm());
}

TEST(Observer, SameInputsGiveTheSameBits) {
  const controller::ObserverParams p = stock_observer();
  controller::ObserverState a, b;
  for (int64_t k = 0; k < 100; ++k) {
    const aliengo_state_t base = resting_base(k, 0.2);
    const arm_state_t arm = arm_at(k, Vec3(0.01 * static_cast<double>(k), -0.3, 0.9), Vec3(0.5, -0.2, 0.1));
    const auto wa = controller::observer_step(p, a, {&base, &arm}).wrench;
    const auto wb = controller::observer_step(p, b, {&base, &arm}).wrench;
    ASSERT_TRUE(wa && wb);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(wa->force[i], wb->force[i]);
  }
}

TEST(Observer, BadInputsGiveNoEstimateAndRestart) {
  const controller::ObserverParams p = stock_observer();
  const Vec3 q = *arm_nominal_configuration(p.arm);
  controller::ObserverState s;
  const aliengo_state_t b0 = resting_base(0, 0.0);
  EXPECT_FALSE(controller::observer_step(p, s, {&b0, nullptr}).wrench);  // no arm state yet
  const arm_state_t a0 = arm_at(0, q, Vec3::Zero());
  ASSERT_TRUE(controller::observer_step(p, s, {&b0, &a0}).wrench);

  arm_state_t nan_arm = arm_at(1, q, Vec3::Zero());
  nan_arm.dq[1] = std::nan("");
  const aliengo_state_t b1 = resting_base(1, 0.0);
  controller::ObserverOutputs out = controller::observer_step(p, s, {&b1, &nan_arm});
  EXPECT_FALSE(out.wrench);
  ASSERT_EQ(out.events.size(), 1u);
  EXPECT_EQ(out.events[0].kind, "observer_reset");
  EXPECT_EQ(out.events[0].source, "zimp-observer");
  EXPECT_EQ(out.events[0].text, "non-finite ARM_STATE");

  const aliengo_state_t b2 = resting_base(2, 0.0);
  const arm_state_t a2 = arm_at(2, q, Vec3::Zero());
  ASSERT_TRUE(controller::observer_step(p, s, {&b2, &a2}).wrench);  // started again
  const arm_state_t old_arm = arm_at(0, q, Vec3::Zero());               // 6 ms old at tick 3
  const aliengo_state_t b3 = resting_base(3, 0.0);
  out = controller::observer_step(p, s, {&b3, &old_arm});
  EXPECT_FALSE(out.wrench);
  ASSERT_EQ(out.events.size(), 1u);
  EXPECT_EQ(out.events[0].text, "ARM_STATE not of this tick");

  aliengo_state_t bad_quat = resting_base(4, 0.0);
  bad_quat.base_orientation[0] = 0.5;
  const arm_state_t a4 = arm_at(4, q, Vec3::Zero());
  EXPECT_FALSE(controller::observer_step(p, s, {&bad_quat, &a4}).wrench);
}

TEST(Observer, ConfigRejectsUnknownKeysAndBadValues) {
  const std::string dir = ::testing::TempDir() + "observer_config";
  std::filesystem::create_directories(dir);
  const std::string arm = stock_config("arm.yaml");
  const auto write = [&](const std::string& body) {
    std::ofstream(dir + "/o.yaml") << "observer:\n  arm_config: " << arm << "\n" << body;
    return dir + "/o.yaml";
  };
  const std::string good = "  payload: 2.0\n  regime: cd\n  jacobian_damping: 0.005\n  stale_after_s: 0.004\n";
  try {
    controller::load_observer_params(write(good + "  gain: 40\n  gian: 40\n"));
    FAIL() << "unknown key accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("o.yaml: observer.gian: unknown key"), std::string::npos) << e.what();
  }
  try {
    controller::load_observer_params(write(good + "  gain: -1\n"));
    FAIL() << "negative gain accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("observer.gain"), std::string::npos) << e.what();
  }
  EXPECT_THROW(controller::load_observer_params(write(good + "  gain: 40\n"), "", -1.0, "xd"), ConfigError);
  const controller::ObserverParams p = controller::load_observer_params(write(good + "  gain: 40\n"), "", 5.0, "ud");
  EXPECT_EQ(p.payload_kg, 5.0);
  EXPECT_EQ(p.gain, 40.0);
}

}  // namespace
}  // namespace zimp::test
