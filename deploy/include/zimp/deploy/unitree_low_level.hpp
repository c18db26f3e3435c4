#pragma once
// The Aliengo's low level as the Unitree legacy SDK exposes it (`LowState` in, `LowCmd` out) mapped
// to and from our messages, without the SDK: templates over any struct with the SDK's member
// names, so the mapping compiles and is tested in every build, and the link that owns the SDK's
// UDP socket (unitree_link.hpp, built only with -DZIMP_UNITREE_SDK_DIR) is a thin shell over it.
//
// The SDK's motor order is ours: FR, FL, RR, RL, each hip, thigh, calf (its FR_0 .. RL_2 are
// motors 0 .. 11; 12 .. 19 are unused on the Aliengo and left as the SDK initialised them).
// Its foot force sensors report raw counts: calibrated here per foot, N = scale (raw - offset).

#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "zimp/aliengo_command_t.hpp"
#include "zimp/aliengo_state_t.hpp"
#include "zimp/core/types.hpp"

namespace zimp::deploy {

inline constexpr int kUnitreeLegMotors = 12;
inline constexpr std::uint8_t kUnitreeMotorServo = 0x0A;  // the motor's closed-loop mode

struct UnitreeLinkParams {
  std::string robot_ip = "192.168.123.10";
  int local_port = 8082, robot_port = 8007;
  // The SDK's Safety::PowerProtect level (1 .. 10, the share of the motors' power allowed, by
  // tenths), a second layer under our supervisor; 0 turns it off.
  int power_protect_level = 1;
  std::array<double, kNumLegs> foot_force_offset{};  // raw counts at no load
  std::array<double, kNumLegs> foot_force_scale{};   // N per count
  double contact_force_n = 20.0;                     // foot_contact: calibrated force above this
};

// datasets/configs/unitree_link.yaml: `unitree_link: {...}`, every key checked (ConfigError naming
// the file and field).
UnitreeLinkParams parse_unitree_link_config(const std::string& yaml_text, const std::string& source);
UnitreeLinkParams load_unitree_link_config(const std::string& path);

// A robot state from the SDK's LowState, stamped `utime` (the bridge's clock: the SDK's 32-bit
// microsecond tick wraps after 71 minutes). The base pose and twist are not the robot's to give:
// orientation the IMU's, angular velocity its gyro, position and linear velocity zero, for the
// bridge's estimator to replace (base_source BASE_FROM_ESTIMATOR). Non-finite sensor values are
// passed on as they came: the estimator and the supervisor refuse them.
template <typename LowState>
aliengo_state_t state_from_low_state(const LowState& low, const UnitreeLinkParams& p, int64_t utime, int64_t seq) {
  aliengo_state_t s{};
  s.utime = utime;
  s.seq = seq;
  s.base_source = aliengo_state_t::BASE_FROM_ESTIMATOR;
  for (int i = 0; i < 4; ++i) {
    s.imu_orientation[i] = low.imu.quaternion[i];  // w, x, y, z in both
    s.base_orientation[i] = low.imu.quaternion[i];
  }
  for (int i = 0; i < 3; ++i) {
    s.imu_gyro[i] = low.imu.gyroscope[i];
    s.imu_accel[i] = low.imu.accelerometer[i];
    s.base_angular_velocity[i] = low.imu.gyroscope[i];
    s.base_position[i] = 0.0;
    s.base_linear_velocity[i] = 0.0;
  }
  for (int j = 0; j < kUnitreeLegMotors; ++j) {
    s.q[j] = low.motorState[j].q;
    s.dq[j] = low.motorState[j].dq;
    s.tau_est[j] = low.motorState[j].tauEst;
  }
  for (int l = 0; l < kNumLegs; ++l) {
    const auto leg = static_cast<std::size_t>(l);
    s.foot_force[l] = p.foot_force_scale[leg] * (static_cast<double>(low.footForce[l]) - p.foot_force_offset[leg]);
    s.foot_contact[l] = s.foot_force[l] > p.contact_force_n;
  }
  s.n_inputs = 0;
  return s;
}

// The supervisor's command into the SDK's LowCmd, the leg motors only: every one in servo mode
// with its q, dq, Kp, Kd and tau (tau = Kp (q - q_m) + Kd (dq - dq_m) + tau on the motor board,
// the law aliengo_command_t states). The supervisor's command is finite and clamped; a
// non-finite value is still never sent: that motor gets zero gains and zero torque (damping off).
template <typename LowCmd>
void low_cmd_from_command(const aliengo_command_t& c, LowCmd& low) {
  for (int j = 0; j < kUnitreeLegMotors; ++j) {
    auto& m = low.motorCmd[j];
    const bool finite = std::isfinite(c.q_des[j]) && std::isfinite(c.dq_des[j]) && std::isfinite(c.kp[j]) &&
                        std::isfinite(c.kd[j]) && std::isfinite(c.tau_ff[j]);
    m.mode = kUnitreeMotorServo;
    m.q = finite ? static_cast<float>(c.q_des[j]) : 0.0f;
    m.dq = finite ? static_cast<float>(c.dq_des[j]) : 0.0f;
    m.Kp = finite ? static_cast<float>(c.kp[j]) : 0.0f;
    m.Kd = finite ? static_cast<float>(c.kd[j]) : 0.0f;
    m.tau = finite ? static_cast<float>(c.tau_ff[j]) : 0.0f;
  }
}

}  // namespace zimp::deploy
