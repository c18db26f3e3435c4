#pragma once
// A scenario file (YAML, datasets/configs/scenarios/): what one simulated session runs. The schema
// is documented in sim/README.md; errors name the file and the field (zimp::ConfigError).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "zimp/common/config_files.hpp"
#include "zimp/core/params.hpp"
#include "zimp/sim/disturbance.hpp"
#include "zimp/sim/ee_reference.hpp"
#include "zimp/sim/model.hpp"
#include "zimp/sim/terrain.hpp"
#include "zimp/teleop_t.hpp"

namespace zimp::sim {

enum class TimingMode { Lockstep, Realtime };
const char* to_string(TimingMode m);

// Sensor noise (standard deviations; all zero = none), drawn from `seed`.
struct NoiseSpec {
  std::uint64_t seed = 0;
  double joint_position = 0.0;  // rad
  double joint_velocity = 0.0;  // rad/s
  double gyro = 0.0;            // rad/s
  double accelerometer = 0.0;   // m/s^2
  bool any() const { return joint_position > 0 || joint_velocity > 0 || gyro > 0 || accelerometer > 0; }
};

// One entry of the scenario's velocity schedule: from `start` s of sim time the controller is
// asked for `velocity` (forward, lateral m/s, yaw rate rad/s, base frame); zero = stand still.
struct VelocityCommand {
  double start = 0.0;
  Vec3 velocity = Vec3::Zero();
};

struct Scenario {
  std::string name;
  ConfigFile file;                 // the scenario itself
  ConfigFile robot_file, arm_file;
  std::vector<ConfigFile> other_files;  // controller, observer, gait configs, terrain file
  RobotParams robot;
  ArmParams arm;
  double payload_kg = 0.0;
  ArmRegime regime = ArmRegime::CD;
  std::string controller_config;     // zimp-controller's config file (controller/ reads it)
  std::string gait_config;           // resolved path, empty when none
  std::string observer_config;       // zimp-observer's config file, empty when none (no observer runs)
  double forward_speed = 0.0;        // m/s asked of the controller (ZIMP_TELEOP START), 0 = stand
  double walk_start = 1.0;           // s of sim time when it is asked
  // What the sim asks of the controller on ZIMP_TELEOP, in time order: `commands:` in the file,
  // else forward_speed at walk_start (one entry; none when it is 0).
  std::vector<VelocityCommand> commands;
  std::optional<EeReferenceSpec> ee_reference;  // `ee_reference:`, none when absent
  TerrainSpec terrain;
  std::vector<Disturbance> disturbances;
  double duration = 10.0;  // s of sim time
  TimingMode timing = TimingMode::Lockstep;
  NoiseSpec noise;

  PlantConfig plant_config() const;  // the plant this scenario runs
  // Every file it names: itself, robot, arm, then controller, observer, gait and terrain files.
  std::vector<std::string> config_paths() const;
};

// Reads FILE and the config files it names (relative paths are relative to FILE's folder).
// Throws InputError (the file cannot be read) or ConfigError naming the file and field.
Scenario load_scenario(const std::string& path);

// The ZIMP_TELEOP messages the schedule asks for up to `now` s, from entry `next` on (advanced
// past them): START with the velocity for a non-zero one, STOP for zero.
std::vector<teleop_t> scheduled_teleop(const std::vector<VelocityCommand>& commands, std::size_t& next, double now,
                                       std::int64_t utime, std::int64_t& seq);
// The same from text (for tests); `source` names it in errors, `base_dir` resolves paths.
Scenario parse_scenario(const std::string& yaml_text, const std::string& source, const std::string& base_dir);

}  // namespace zimp::sim
