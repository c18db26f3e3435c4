#pragma once
// The bridge's safety supervisor: what stands between the controller's ALIENGO_COMMAND and the
// motors, independent of the controller (its own checks, its own config). A pure step function
// (controller/step.hpp's pattern): parameters, state, `supervisor_step`; no I/O, no clock of its
// own: the caller gives the time of the tick and when each input was received, on the robot's
// clock (the bridge's loop), so the same inputs give the same command.
//
// Modes: Waiting (no command yet: joint damping), Active (the controller's command, clamped, its
// gains ramped up over soft_start_s on entering), then on any fault, latched until restart:
// Damping (kp = 0, tau_ff = 0, joint damping only) for damping_s, LyingDown (a slow joint-space
// move to the folded pose) and Down (holding it). Faults: no command within startup_timeout_s,
// a stale command (received too long ago, or answering a robot state too much older than the
// latest: a queue the bridge drained late stamps old messages fresh), a non-finite command, a
// stale state, a frozen state (the same sensors for frozen_state_ticks states), a non-finite or
// non-unit state, tilt beyond max_tilt_rad, e-stop, and the loop itself late (its ticks further
// apart than max_tick_gap_s: the motors ran that long on an old command).
// Clamps, on every command passed: gains to [0, max], position targets to the joint range less a
// margin, velocity targets to the motor's limit, the torque the command makes at the measured
// state to the motor's limit (by its feed-forward).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "zimp/aliengo_command_t.hpp"
#include "zimp/aliengo_state_t.hpp"
#include "zimp/core/params.hpp"

namespace zimp::deploy {

struct SupervisorParams {
  RobotParams robot;                // joint range, torque and velocity limits
  double startup_timeout_s{};       // no command at all this long after the first state: fault
  double command_timeout_s{};       // the latest command received longer ago than this: fault
  double max_command_lag_s{};       // the latest command answers a state this much older than the latest: fault
  double state_timeout_s{};         // the latest state received longer ago than this: fault
  double max_tick_gap_s{};          // the supervisor's own ticks further apart than this: fault
  int frozen_state_ticks{};         // this many states in a row with bit-identical sensors: fault
  double max_tilt_rad{};            // the IMU's z axis from vertical (MIT Cheetah: 0.5)
  double max_zmp_outside_m{};       // the ZMP from the IMU this far outside the stance feet's polygon ...
  double zmp_outside_s{};           // ... for this long: fault (the robot tips over an edge of its support)
  double joint_limit_margin_rad{};  // position targets stay this far inside the joint range
  double max_kp{}, max_kd{};        // N m/rad, N m s/rad
  double soft_start_s{};            // gains and feed-forward ramp from 0 to 1 on entering Active
  Vec3 damping_kd = Vec3::Zero();   // N m s/rad per joint (hip, thigh, calf) in Damping
  double damping_s{};               // time in Damping before lying down
  Vec3 lie_down_joints = Vec3::Zero();  // the folded pose (hip, thigh, calf), rad
  double lie_down_s{};              // the move's duration
  Vec3 lie_down_kp = Vec3::Zero(), lie_down_kd = Vec3::Zero();
};

// The `supervisor:` section of a YAML file; every key required, unknown keys are errors.
SupervisorParams parse_supervisor_config(const std::string& yaml_text, const std::string& source, const RobotParams& robot);

enum class SupervisorMode { Waiting, Active, Damping, LyingDown, Down };
const char* to_string(SupervisorMode m);
// The ALIENGO_COMMAND mode a supervisor mode sends when it does not pass the controller's.
int8_t command_mode(SupervisorMode m);

struct SupervisorState {
  SupervisorMode mode = SupervisorMode::Waiting;
  std::optional<int64_t> first_state_us;  // when the first state arrived (startup timeout)
  int64_t mode_since_us = 0;
  std::optional<int64_t> last_tick_us;
  std::string fault;                      // the latched fault's kind, empty before one
  // Freshness and freezing of the state: the last state seen (by seq) and its sensors.
  bool have_state = false;
  int64_t last_state_seq = 0;
  int identical_states = 0;
  double zmp_margin = 0.0;                      // the latest state's (imu_zmp_margin), when it had one
  std::optional<int64_t> zmp_outside_since_us;  // since when it has been beyond the limit
  double last_sensors[34] = {};             // q, dq, gyro, accel, imu quaternion
  double lie_down_from[12] = {};            // the joints where the move started
  double hold_q[12] = {};                   // the last measured joints (targets when the state stops)
  int64_t commands_passed = 0;
  int64_t values_clamped = 0;               // fields a clamp changed, over the run
};

struct SupervisorInput {
  int64_t now_us = 0;                            // this tick, robot clock
  const aliengo_state_t* state = nullptr;        // the latest robot state (nullptr: none yet)
  int64_t state_received_us = 0;
  const aliengo_command_t* command = nullptr;    // the latest controller command (nullptr: none yet)
  int64_t command_received_us = 0;
  bool estop = false;                            // an e-stop was asked (ZIMP_TELEOP, keyboard)
};

struct SupervisorEvent {
  std::string kind;  // "fault", "mode"
  std::string text;  // "stale_command: last ALIENGO_COMMAND 0.024 s old (limit 0.02 s)"
  double value = 0;  // the measured quantity (s, rad), 0 when none
};

struct SupervisorOutput {
  aliengo_command_t command;   // what the motors get this tick; always finite
  SupervisorMode mode = SupervisorMode::Waiting;
  std::vector<SupervisorEvent> events;
  int clamped = 0;             // fields a clamp changed this tick
};

SupervisorOutput supervisor_step(const SupervisorParams& p, SupervisorState& s, const SupervisorInput& in);

// Every target, gain and feed-forward finite.
bool command_finite(const aliengo_command_t& c);

// The IMU's z axis from vertical, rad (NaN for a non-finite quaternion).
double imu_tilt_rad(const aliengo_state_t& state);

// The signed margin (m, positive inside) of the ZMP to the support polygon of the feet the state
// says are in contact, from the state alone: the feet by leg kinematics, the base origin standing
// in for the CoM, the acceleration from the IMU's specific force, all turned level by the IMU's
// orientation; ZMP = -h f_xy / f_z for a CoM h above the stance feet. Independent of the
// controller and its plan. nullopt with fewer than three feet down, a non-finite field, or a
// specific force under half of gravity (airborne: no ZMP).
std::optional<double> imu_zmp_margin(const RobotParams& robot, const aliengo_state_t& state);

}  // namespace zimp::deploy
