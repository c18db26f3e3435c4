#pragma once
// Messages filled with distinct, non-default values in every field, for round-trip tests.

#include <string>

#include "zimp/build_id_t.hpp"
#include "zimp/channels.hpp"
#include "zimp/config_file_t.hpp"
#include "zimp/input_ref_t.hpp"

namespace zimp::test {

inline double value_at(int i) { return 0.5 + 1.25 * i; }

template <typename T, std::size_t N>
void fill_array(T (&a)[N], int offset) {
  for (std::size_t i = 0; i < N; ++i) a[i] = static_cast<T>(value_at(offset + static_cast<int>(i)));
}

template <typename Msg>
void fill_inputs(Msg& m) {
  m.inputs = {input_ref_t{"ALIENGO_STATE", 41, 123456}, input_ref_t{"ARM_STATE", 40, 123400}};
  m.n_inputs = static_cast<int32_t>(m.inputs.size());
}

inline session_t make_session() {
  session_t m{};
  m.utime = 1'000'000; m.seq = 0; m.session_id = "2026-12-13T13-40-00-sim-1";
  m.source = session_t::SOURCE_SIM; m.robot = "aliengo"; m.scenario = "table1_flat";
  m.note = "round trip"; m.piece = 2; m.channel_regex = "^(?!SIM_).*"; m.channel_regex_inverted = true;
  m.configs = {config_file_t{"arm.yaml", "arm:\n  mass: 1.5\n", "ab12"}};
  m.n_configs = 1;
  m.builds = {build_id_t{"zimp", "0.1.0", "deadbeef", "GNU 12.2.0 x86_64 -O3"}, build_id_t{"zimp-sim", "0.1.0", "cafe", "GNU 12.2.0 x86_64 -O3"}};
  m.n_builds = 2;
  return m;
}

inline aliengo_state_t make_aliengo_state() {
  aliengo_state_t m{};
  m.utime = 2'000'002; m.seq = 7; m.base_source = aliengo_state_t::BASE_FROM_ESTIMATOR;
  fill_array(m.base_position, 1); fill_array(m.base_orientation, 4); fill_array(m.base_linear_velocity, 8);
  fill_array(m.base_angular_velocity, 11); fill_array(m.imu_orientation, 14); fill_array(m.imu_gyro, 18);
  fill_array(m.imu_accel, 21); fill_array(m.q, 24); fill_array(m.dq, 36); fill_array(m.tau_est, 48);
  m.foot_contact[0] = true; m.foot_contact[2] = true; fill_array(m.foot_force, 60);
  fill_inputs(m);
  return m;
}

inline arm_state_t make_arm_state() {
  arm_state_t m{};
  m.utime = 3; m.seq = 9; fill_array(m.q, 2); fill_array(m.dq, 5);
  return m;
}

inline aliengo_command_t make_aliengo_command() {
  aliengo_command_t m{};
  m.utime = 4; m.seq = 10; m.mode = aliengo_command_t::MODE_WALK;
  fill_array(m.q_des, 0); fill_array(m.dq_des, 12); fill_array(m.kp, 24); fill_array(m.kd, 36);
  fill_array(m.tau_ff, 48); fill_inputs(m);
  return m;
}

inline plan_t make_plan() {
  plan_t m{};
  m.utime = 5; m.seq = 11; m.solver_status = plan_t::STATUS_MAX_ITER; m.solver = "ipopt";
  m.iterations = 17; m.solve_time_s = 0.0042; m.dt = 0.04; m.n_nodes = 3;
  m.grf.assign(3, std::vector<double>(12, 1.5)); m.base_state.assign(3, std::vector<double>(12, -2.0));
  m.arm_state.assign(3, std::vector<double>(6, 0.25)); m.zmp.assign(3, std::vector<double>(2, 0.125));
  m.margin = {0.05, 0.04, 0.03}; m.slack = {0.0, 0.001, 0.002};
  m.contact.assign(3, std::vector<int8_t>{1, 0, 1, 1});
  fill_inputs(m);
  return m;
}

inline wrench_t make_wrench() {
  wrench_t m{};
  m.utime = 6; m.seq = 12; fill_array(m.force, 0); fill_array(m.torque, 3); fill_array(m.point, 6);
  for (int r = 0; r < 6; ++r) fill_array(m.covariance[r], 10 * r);
  fill_array(m.residual, 70); fill_inputs(m);
  return m;
}

inline gait_t make_gait() {
  gait_t m{};
  m.utime = 7; m.seq = 13; m.gait = "back_diagonal_crawl"; m.phase = 0.375; m.step_frequency_hz = 0.5;
  m.duty_factor = 0.7; m.contact[1] = true; m.contact[3] = true; fill_array(m.swing_phase, 1);
  for (int f = 0; f < 4; ++f) fill_array(m.footholds[f], 3 * f);
  fill_inputs(m);
  return m;
}

inline teleop_t make_teleop() {
  teleop_t m{};
  m.utime = 8; m.seq = 14; m.command = teleop_t::COMMAND_START; fill_array(m.base_velocity, 0);
  m.ee_reference_active = true; fill_array(m.ee_reference, 3);
  return m;
}

inline terrain_t make_terrain() {
  terrain_t m{};
  m.utime = 9; m.seq = 15; m.source = "sim:rough seed=3"; m.resolution = 0.02; m.sha256 = "00ff";
  m.octree = {0, 1, 2, 127, 128, 42}; m.n_bytes = static_cast<int32_t>(m.octree.size());
  return m;
}

inline event_t make_event() {
  event_t m{};
  m.utime = 10; m.seq = 16; m.source = "zimp-sim"; m.kind = "disturbance_start";
  m.text = "impulse 1 of 8"; m.value = 30.0; fill_inputs(m);
  return m;
}

inline sim_truth_t make_sim_truth() {
  sim_truth_t m{};
  m.utime = 11; m.seq = 17; fill_array(m.ee_force, 0); fill_array(m.ee_position, 3);
  fill_array(m.arm_base_force, 6); fill_array(m.arm_base_torque, 9); m.contact[3] = true;
  for (int f = 0; f < 4; ++f) fill_array(m.contact_force[f], 12 + 3 * f);
  fill_array(m.base_acceleration, 30); fill_array(m.com_position, 33); fill_array(m.com_acceleration, 36);
  m.total_mass = 28.64; fill_inputs(m);
  return m;
}

}  // namespace zimp::test
