#pragma once
// The MuJoCo plant, split as MuJoCo splits it: `Plant` is the compiled model and the indices
// into it (immutable, like mjModel), `PlantState` is everything that changes (mjData plus the
// quantities derived at each tick), and free functions advance and read it.
//
// One call of `step_tick` is one 500 Hz control tick: `config.substeps` physics steps with the
// joint command applied as the Unitree low level does (PD plus feed-forward per joint, evaluated
// at every physics step, clamped to the motor torque limits), then a forward pass so that every
// readout (contacts, sensors, CoM) describes the state at the end of the tick, but the
// accelerometer's, which is the specific force the tick's steps integrated (imu_specific_force).

#include <array>
#include <memory>

#include <mujoco/mujoco.h>

#include "zimp/core/types.hpp"
#include "zimp/sim/model.hpp"

namespace zimp::sim {

inline constexpr int kNumLegJoints = 12;
using LegVector = std::array<double, kNumLegJoints>;  // index 3 * leg + joint (hip, thigh, calf)

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

class Plant {
 public:
  // Builds the MJCF from the config, compiles it, fills the height field. Throws
  // std::runtime_error carrying MuJoCo's message when the model does not compile.
  explicit Plant(PlantConfig config);

  const mjModel& model() const { return *model_; }
  const PlantConfig& config() const { return config_; }
  const HeightMap& height_map() const { return height_map_; }
  const std::string& mjcf() const { return mjcf_; }
  double tick_seconds() const { return config_.timestep * config_.substeps; }
  double total_mass() const { return total_mass_; }

  // Indices into the model.
  std::array<int, kNumLegJoints> leg_qpos{}, leg_dof{}, leg_actuator{};
  std::array<int, kNumArmJoints> arm_qpos{}, arm_dof{};
  std::array<int, kNumLegs> foot_geom{};
  int trunk_body = -1;
  int arm_body = -1;  // the arm's first link (its origin is the mount)
  int ee_body = -1;   // the arm's last link; the end-effector point is ee_site
  int ee_site = -1;
  int imu_site = -1;
  int root_qpos = -1;  // free joint (-1 with a fixed base)
  int accel_sensor_adr = -1, gyro_sensor_adr = -1;

 private:
  PlantConfig config_;
  HeightMap height_map_;
  std::string mjcf_;
  std::unique_ptr<mjModel, ModelDeleter> model_;
  double total_mass_ = 0.0;
};

// The low-level joint command (Unitree semantics), per leg joint.
struct JointCommand {
  LegVector q_des{}, dq_des{}, kp{}, kd{}, tau_ff{};
};
// Zero gains and torques: the motors are limp.
JointCommand limp_command();

struct PlantState {
  std::unique_ptr<mjData, DataDeleter> data;
  LegVector applied_torque{};      // what the motors gave at the last physics step, N m
  Vec3 ee_force = Vec3::Zero();    // disturbance on the end-effector, world, N
  Vec3 com_velocity = Vec3::Zero();
  Vec3 com_acceleration = Vec3::Zero();  // whole system, finite difference over the last tick
  Vec3 angular_momentum = Vec3::Zero();       // whole system about its CoM, world
  Vec3 angular_momentum_rate = Vec3::Zero();  // finite difference over the last tick
  Vec3 base_velocity = Vec3::Zero();
  Vec3 base_acceleration = Vec3::Zero();  // base origin, world, finite difference over the last tick
  // The accelerometer's reading: the specific force the physics steps of the last tick
  // integrated (each step's change of the base origin's velocity over its length, less gravity,
  // in the base frame at the step's start; their mean), as a strapdown IMU's velocity increment
  // over its sample period. Not the acceleration at the tick's end state: that one was never
  // integrated (the next tick's command replaces the one it was computed under).
  Vec3 imu_specific_force = Vec3::Zero();
  double time() const { return data->time; }
};

// A state at the standing pose: legs at robot.standing_joints with the feet on the ground at the
// origin, arm at its nominal configuration, at rest.
PlantState make_state(const Plant& plant);

// One control tick. `ee_force` is held over the tick (world frame, at the end-effector point).
void step_tick(const Plant& plant, PlantState& state, const JointCommand& command, const Vec3& ee_force);

// Motor torque of the Unitree low level for one joint state, clamped to the limits.
LegVector low_level_torque(const Plant& plant, const JointCommand& command, const LegVector& q, const LegVector& dq);

// ---- readouts (valid after make_state or step_tick) ----
struct FootContacts {
  std::array<bool, kNumLegs> touching{};   // the foot has a contact with normal force above 1 N
  std::array<Vec3, kNumLegs> force{};      // contact force of the ground on the foot, world, N
  std::array<Vec3, kNumLegs> point{};      // force-weighted contact point, world, m
  std::array<double, kNumLegs> normal_force{};  // along the contact normals, N
};
FootContacts foot_contacts(const Plant& plant, const PlantState& state);

// Centre of pressure of the foot contact forces on the horizontal plane z = ground_height:
// the point where the contact forces' moment has no horizontal part. NaN when unloaded.
Vec2 centre_of_pressure(const FootContacts& contacts, double ground_height = 0.0);

LegVector leg_positions(const Plant& plant, const PlantState& state);
LegVector leg_velocities(const Plant& plant, const PlantState& state);
Vec3 arm_positions(const Plant& plant, const PlantState& state);
Vec3 arm_velocities(const Plant& plant, const PlantState& state);
Vec3 base_position(const Plant& plant, const PlantState& state);
Quat base_orientation(const Plant& plant, const PlantState& state);  // base to world
Vec3 base_linear_velocity(const Plant& plant, const PlantState& state);   // world
Vec3 base_angular_velocity(const Plant& plant, const PlantState& state);  // base frame
Vec3 imu_accelerometer(const Plant& plant, const PlantState& state);      // base frame: imu_specific_force
Vec3 imu_gyro(const Plant& plant, const PlantState& state);
Vec3 ee_position(const Plant& plant, const PlantState& state);  // world
Vec3 system_com(const PlantState& state);                        // robot + arm + payload, world

// The wrench the world applies to hold a fixed base (fixed_base only): force and its moment about
// the world origin. Needs the forward pass of step_tick (computed there).
struct Wrench {
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
};
Wrench base_support_wrench(const Plant& plant, const PlantState& state);
// The wrench the arm exerts on the trunk at the mount (world frame; moment about the mount).
Wrench arm_mount_wrench(const Plant& plant, const PlantState& state);

// Fell by the robot config's fall limits (core/fall.hpp): the base below fall.min_base_height
// above the ground under it, or its z axis tilted more than fall.max_tilt_rad.
bool has_fallen(const Plant& plant, const PlantState& state);

}  // namespace zimp::sim
