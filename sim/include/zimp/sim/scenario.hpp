#pragma once
// A scenario file (YAML, datasets/configs/scenarios/): what one simulated session runs. The schema
// is documented in sim/README.md; errors name the file and the field (zimp::ConfigError).

#include <cstdint>
#include <string>
#include <vector>

#include "zimp/common/config_files.hpp"
#include "zimp/core/params.hpp"
#include "zimp/sim/disturbance.hpp"
#include "zimp/sim/model.hpp"
#include "zimp/sim/terrain.hpp"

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

struct Scenario {
  std::string name;
  ConfigFile file;                 // the scenario itself
  ConfigFile robot_file, arm_file;
  std::vector<ConfigFile> other_files;  // gait, controller config, terrain file
  RobotParams robot;
  ArmParams arm;
  double payload_kg = 0.0;
  ArmRegime regime = ArmRegime::CD;
  std::string controller_config;     // zimp-controller's config file (controller/ reads it)
  std::string gait_config;           // resolved path, empty when none
  double forward_speed = 0.0;        // m/s asked of the controller (ZIMP_TELEOP START), 0 = stand
  double walk_start = 1.0;           // s of sim time when it is asked
  TerrainSpec terrain;
  std::vector<Disturbance> disturbances;
  double duration = 10.0;  // s of sim time
  TimingMode timing = TimingMode::Lockstep;
  NoiseSpec noise;

  PlantConfig plant_config() const;  // the plant this scenario runs
  // Every file it names: itself, robot, arm, then controller, gait and terrain files.
  std::vector<std::string> config_paths() const;
};

// Reads FILE and the config files it names (relative paths are relative to FILE's folder).
// Throws InputError (the file cannot be read) or ConfigError naming the file and field.
Scenario load_scenario(const std::string& path);
// The same from text (for tests); `source` names it in errors, `base_dir` resolves paths.
Scenario parse_scenario(const std::string& yaml_text, const std::string& source, const std::string& base_dir);

}  // namespace zimp::sim
