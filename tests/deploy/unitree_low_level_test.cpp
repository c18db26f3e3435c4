// The Unitree link's mapping (deploy/unitree_low_level.hpp) on structs with the SDK's member names
// in both shapes its releases use: C arrays (v3.2) and std::array (v3.3). Motor i is our joint i
// (FR, FL, RR, RL; hip, thigh, calf), foot forces are calibrated, a command reaches every leg
// motor in servo mode and never a non-finite value; the link's config names a bad key.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "zimp/core/config.hpp"
#include "zimp/deploy/unitree_low_level.hpp"

namespace {

using zimp::aliengo_command_t;
using zimp::aliengo_state_t;
using zimp::ConfigError;
using zimp::deploy::low_cmd_from_command;
using zimp::deploy::parse_unitree_link_config;
using zimp::deploy::state_from_low_state;
using zimp::deploy::UnitreeLinkParams;

// v3.2's shape: C arrays.
struct ImuC {
  float quaternion[4];
  float gyroscope[3];
  float accelerometer[3];
};
struct MotorStateC {
  std::uint8_t mode;
  float q, dq, ddq, tauEst;
};
struct LowStateC {
  ImuC imu;
  MotorStateC motorState[20];
  std::int16_t footForce[4];
  std::uint32_t tick;
};
struct MotorCmdC {
  std::uint8_t mode;
  float q, dq, tau, Kp, Kd;
};
struct LowCmdC {
  MotorCmdC motorCmd[20];
};

// v3.3's shape: std::array.
struct ImuA {
  std::array<float, 4> quaternion;
  std::array<float, 3> gyroscope, accelerometer;
};
struct LowStateA {
  ImuA imu;
  std::array<MotorStateC, 20> motorState;
  std::array<std::int16_t, 4> footForce;
  std::uint32_t tick;
};
struct LowCmdA {
  std::array<MotorCmdC, 20> motorCmd;
};

UnitreeLinkParams calibrated() {
  UnitreeLinkParams p;
  p.foot_force_offset = {10, 20, 30, 40};
  p.foot_force_scale = {0.5, 1.0, 2.0, 4.0};
  p.contact_force_n = 20.0;
  return p;
}

template <typename LowState>
LowState robot_state() {
  LowState low{};
  const float quat[4] = {0.9f, 0.1f, -0.2f, 0.3f};
  for (int i = 0; i < 4; ++i) low.imu.quaternion[i] = quat[i];
  for (int i = 0; i < 3; ++i) {
    low.imu.gyroscope[i] = 0.1f * static_cast<float>(i + 1);
    low.imu.accelerometer[i] = -1.0f * static_cast<float>(i + 1);
  }
  for (int m = 0; m < 20; ++m) {
    low.motorState[m].q = 0.01f * static_cast<float>(m);
    low.motorState[m].dq = -0.5f * static_cast<float>(m);
    low.motorState[m].tauEst = 2.0f * static_cast<float>(m);
  }
  const std::int16_t raw[4] = {10, 30, 50, 100};  // 0, 10, 40, 240 N calibrated
  for (int l = 0; l < 4; ++l) low.footForce[l] = raw[l];
  low.tick = 123;
  return low;
}

template <typename LowState>
void expect_state_mapped() {
  const LowState low = robot_state<LowState>();
  const aliengo_state_t s = state_from_low_state(low, calibrated(), 5'000'000, 7);
  EXPECT_EQ(s.utime, 5'000'000);
  EXPECT_EQ(s.seq, 7);
  EXPECT_EQ(s.base_source, aliengo_state_t::BASE_FROM_ESTIMATOR);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s.imu_orientation[i], static_cast<double>(low.imu.quaternion[i]));  // w, x, y, z
    EXPECT_EQ(s.base_orientation[i], s.imu_orientation[i]);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s.imu_gyro[i], static_cast<double>(low.imu.gyroscope[i]));
    EXPECT_EQ(s.imu_accel[i], static_cast<double>(low.imu.accelerometer[i]));
    EXPECT_EQ(s.base_angular_velocity[i], s.imu_gyro[i]);
    EXPECT_EQ(s.base_position[i], 0.0);
    EXPECT_EQ(s.base_linear_velocity[i], 0.0);
  }
  for (int j = 0; j < 12; ++j) {  // motor j is joint j
    EXPECT_EQ(s.q[j], static_cast<double>(low.motorState[j].q)) << j;
    EXPECT_EQ(s.dq[j], static_cast<double>(low.motorState[j].dq)) << j;
    EXPECT_EQ(s.tau_est[j], static_cast<double>(low.motorState[j].tauEst)) << j;
  }
  const double newtons[4] = {0.0, 10.0, 40.0, 240.0};
  const bool contact[4] = {false, false, true, true};
  for (int l = 0; l < 4; ++l) {
    EXPECT_DOUBLE_EQ(s.foot_force[l], newtons[l]) << l;
    EXPECT_EQ(s.foot_contact[l], contact[l]) << l;
  }
  EXPECT_EQ(s.n_inputs, 0);
}

TEST(UnitreeLowLevel, StateMotorIIsJointIAndFootForcesAreCalibrated) {
  expect_state_mapped<LowStateC>();
  expect_state_mapped<LowStateA>();
}

aliengo_command_t walking_command() {
  aliengo_command_t c{};
  for (int j = 0; j < 12; ++j) {
    c.q_des[j] = 0.1 * j;
    c.dq_des[j] = -0.2 * j;
    c.kp[j] = 20.0 + j;
    c.kd[j] = 1.0 + 0.1 * j;
    c.tau_ff[j] = -3.0 + 0.5 * j;
  }
  return c;
}

template <typename LowCmd>
void expect_command_mapped() {
  LowCmd low{};
  for (int m = 12; m < 20; ++m) low.motorCmd[m].Kp = 99.0f;  // what the SDK's init left there
  aliengo_command_t c = walking_command();
  c.tau_ff[5] = std::numeric_limits<double>::quiet_NaN();
  low_cmd_from_command(c, low);
  for (int j = 0; j < 12; ++j) {
    const auto& m = low.motorCmd[j];
    EXPECT_EQ(m.mode, zimp::deploy::kUnitreeMotorServo) << j;
    if (j == 5) {  // the non-finite motor: no gains, no torque
      EXPECT_EQ(m.Kp, 0.0f);
      EXPECT_EQ(m.Kd, 0.0f);
      EXPECT_EQ(m.tau, 0.0f);
      continue;
    }
    EXPECT_EQ(m.q, static_cast<float>(c.q_des[j])) << j;
    EXPECT_EQ(m.dq, static_cast<float>(c.dq_des[j])) << j;
    EXPECT_EQ(m.Kp, static_cast<float>(c.kp[j])) << j;
    EXPECT_EQ(m.Kd, static_cast<float>(c.kd[j])) << j;
    EXPECT_EQ(m.tau, static_cast<float>(c.tau_ff[j])) << j;
  }
  for (int m = 12; m < 20; ++m) EXPECT_EQ(low.motorCmd[m].Kp, 99.0f) << m;  // not the Aliengo's
}

TEST(UnitreeLowLevel, CommandReachesEveryLegMotorInServoModeNeverNonFinite) {
  expect_command_mapped<LowCmdC>();
  expect_command_mapped<LowCmdA>();
}

const char* kConfig = R"(unitree_link:
  robot_ip: 192.168.123.10
  local_port: 8082
  robot_port: 8007
  power_protect_level: 3
  foot_force_offset: [1, 2, 3, 4]
  foot_force_scale: [0.1, 0.2, 0.3, 0.4]
  contact_force_n: 25.0
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(UnitreeLowLevel, ConfigIsReadAndEveryBadKeyIsNamed) {
  const UnitreeLinkParams p = parse_unitree_link_config(kConfig, "link.yaml");
  EXPECT_EQ(p.robot_ip, "192.168.123.10");
  EXPECT_EQ(p.local_port, 8082);
  EXPECT_EQ(p.robot_port, 8007);
  EXPECT_EQ(p.power_protect_level, 3);
  EXPECT_EQ(p.foot_force_offset[3], 4.0);
  EXPECT_EQ(p.foot_force_scale[1], 0.2);
  EXPECT_EQ(p.contact_force_n, 25.0);
  struct Bad {
    std::string from, to, field;
  };
  for (const Bad& b : {Bad{"contact_force_n", "contact_force", "unitree_link.contact_force"},
                       Bad{"local_port: 8082", "local_port: 70000", "unitree_link.local_port"},
                       Bad{"power_protect_level: 3", "power_protect_level: 11", "unitree_link.power_protect_level"},
                       Bad{"[0.1, 0.2, 0.3, 0.4]", "[0.1, 0.2, 0.3]", "unitree_link.foot_force_scale"},
                       Bad{"[0.1, 0.2, 0.3, 0.4]", "[0.1, 0, 0.3, 0.4]", "unitree_link.foot_force_scale[1]"}}) {
    try {
      parse_unitree_link_config(replaced(kConfig, b.from, b.to), "link.yaml");
      ADD_FAILURE() << b.to << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("link.yaml: " + b.field), std::string::npos) << e.what();
    }
  }
}

}  // namespace
