#pragma once
// Hand-built sessions with known answers: a robot standing in its standing pose on flat ground,
// with the simulator's truth moved by the test (CoM, forces), written as message sequences or
// as LCM logs.

#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "zimp/channels.hpp"
#include "zimp/checks/system_model.hpp"
#include "zimp/core/config.hpp"

namespace zimp::test {

inline std::string read_config(const std::string& name) {
  std::ifstream in(std::string(ZIMP_SOURCE_DIR) + "/datasets/configs/" + name);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
inline RobotParams test_robot() { return parse_robot_config(read_config("aliengo.yaml"), "aliengo.yaml"); }
inline ArmParams test_arm() { return parse_arm_config(read_config("arm.yaml"), "arm.yaml"); }

constexpr int64_t kTick_us = 2000;  // 500 Hz
constexpr int64_t kStart_us = 1'000'000;

// Standing pose, base level at the standing height, IMU at rest, all feet in contact.
inline aliengo_state_t standing_state(const RobotParams& robot, int k) {
  aliengo_state_t s{};
  s.utime = kStart_us + k * kTick_us;
  s.seq = k;
  s.base_position[2] = robot.standing_height;
  s.base_orientation[0] = 1.0;
  s.imu_orientation[0] = 1.0;
  s.imu_accel[2] = kGravity;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int j = 0; j < 3; ++j) s.q[3 * leg + j] = robot.standing_joints[j];
    s.foot_contact[leg] = true;
    s.foot_force[leg] = 60.0;
  }
  return s;
}

// The operator asking for the end-effector at `ref` (world), held still.
inline teleop_t ee_reference_teleop(int64_t utime, int64_t seq, const Vec3& ref) {
  teleop_t tp{};
  tp.utime = utime;
  tp.seq = seq;
  tp.ee_reference_active = true;
  for (int i = 0; i < 3; ++i) tp.ee_reference[i] = ref[i];
  return tp;
}

// Truth of a still system of 30 kg with its CoM at (x, y, 0.3) and no disturbance.
inline sim_truth_t still_truth(int64_t utime, int64_t seq, double x, double y = 0.0) {
  sim_truth_t t{};
  t.utime = utime;
  t.seq = seq;
  t.total_mass = 30.0;
  t.com_position[0] = x;
  t.com_position[1] = y;
  t.com_position[2] = 0.3;
  t.ee_position[0] = 0.6;
  t.ee_position[2] = 0.3;
  return t;
}

// A plan whose node 0 commands `grf` on the feet in contact, with a predicted margin.
inline plan_t plan_at(int64_t utime, int64_t seq, const std::array<Vec3, kNumLegs>& grf, double margin, int64_t state_utime,
                      double solve_time_s = 0.005, int8_t status = plan_t::STATUS_OK) {
  plan_t p{};
  p.utime = utime;
  p.seq = seq;
  p.solver_status = status;
  p.solver = "test";
  p.solve_time_s = solve_time_s;
  p.dt = 0.02;
  p.n_nodes = 1;
  p.grf.assign(1, std::vector<double>(12, 0.0));
  p.base_state.assign(1, std::vector<double>(12, 0.0));
  p.arm_state.assign(1, std::vector<double>(6, 0.0));
  p.zmp.assign(1, std::vector<double>(2, 0.0));
  p.margin = {margin};
  p.slack = {0.0};
  p.contact.assign(1, std::vector<int8_t>(4, 1));
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    for (int a = 0; a < 3; ++a) p.grf[0][3 * leg + static_cast<std::size_t>(a)] = grf[leg][a];
  }
  p.inputs = {input_ref_t{channel::kAliengoState, 0, state_utime}};
  p.n_inputs = 1;
  return p;
}

// Front edge of the standing support polygon: the smaller x of FR and FL.
inline double standing_front_x(const RobotParams& robot) {
  const auto feet = checks::foot_contact_points(robot, standing_state(robot, 0));
  return std::min(feet[0].x(), feet[1].x());
}

// Writes messages as an LCM log in the order given.
class LogWriter {
 public:
  explicit LogWriter(const std::string& path) : log_(path, "w") {}
  template <typename T>
  void write(const std::string& channel, const T& msg) {
    std::vector<uint8_t> buf(static_cast<std::size_t>(msg.getEncodedSize()));
    msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
    lcm::LogEvent e{};
    e.eventnum = n_++;
    e.timestamp = msg.utime;
    e.channel = channel;
    e.datalen = static_cast<int32_t>(buf.size());
    e.data = buf.data();
    log_.writeEvent(&e);
  }

 private:
  lcm::LogFile log_;
  int64_t n_ = 0;
};

}  // namespace zimp::test
