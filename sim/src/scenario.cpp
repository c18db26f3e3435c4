#include "zimp/sim/scenario.hpp"

#include <filesystem>
#include <stdexcept>

#include "zimp/core/arm_modes.hpp"
#include "zimp/common/error.hpp"
#include "zimp/core/config.hpp"

namespace zimp::sim {
namespace {

namespace fs = std::filesystem;

std::string resolve(const std::string& base_dir, const std::string& name) {
  const fs::path p(name);
  return p.is_absolute() ? name : (fs::path(base_dir) / p).lexically_normal().string();
}

// The text of a file the scenario names; a missing one is the scenario field's error.
ConfigFile read_named(const ConfigReader& r, const std::string& key, const std::string& base_dir) {
  const std::string path = resolve(base_dir, r.text(key));
  try {
    return read_config_file(path);
  } catch (const InputError&) {
    r.fail(key, "cannot read '" + path + "'");
  }
}

Vec3 direction(const ConfigReader& r) {
  if (!r.has("direction")) return Vec3::UnitX();
  const Vec3 d = r.vec3("direction");
  if (d.norm() < 1e-9) r.fail("direction", "must not be zero");
  return d.normalized();
}

Disturbance parse_disturbance(const ConfigReader& r) {
  Disturbance d;
  const std::string type = r.text("type");
  d.start = r.non_negative("start");
  d.direction = direction(r);
  if (type == "impulse_train") {
    d.type = DisturbanceType::ImpulseTrain;
    d.amplitude = r.number_or("amplitude", 30.0);
    d.count = static_cast<int>(r.number_or("count", 8.0));
    if (d.count < 1 || d.count != r.number_or("count", 8.0)) r.fail("count", "must be a whole number >= 1");
    d.pulse_width = r.has("pulse_width") ? r.positive("pulse_width") : 0.2;
    d.period = r.has("period") ? r.positive("period") : 2.0;
    if (d.period < d.pulse_width) r.fail("period", "must be at least pulse_width");
  } else if (type == "sinusoid") {
    d.type = DisturbanceType::Sinusoid;
    d.amplitude = r.number_or("amplitude", 20.0);
    d.frequency = r.has("frequency") ? r.positive("frequency") : 1.0;
    d.duration = r.positive("duration");
  } else if (type == "chirp") {
    d.type = DisturbanceType::Chirp;
    d.amplitude = r.number_or("amplitude", 5.0);
    d.f_start = r.has("f_start") ? r.positive("f_start") : 1.0;
    d.f_end = r.has("f_end") ? r.positive("f_end") : 100.0;
    if (d.f_end <= d.f_start) r.fail("f_end", "must be above f_start");
    d.duration = r.positive("duration");
  } else if (type == "pull_release") {
    d.type = DisturbanceType::PullRelease;
    d.amplitude = r.number_or("amplitude", 20.0);
    d.ramp = r.has("ramp") ? r.positive("ramp") : 1.0;
    d.hold = r.has("hold") ? r.positive("hold") : 3.0;
  } else {
    r.fail("type", "unknown disturbance type '" + type + "' (expected impulse_train, sinusoid, chirp or pull_release)");
  }
  return d;
}

// What the seeded terrains (rough, blocks) share: the seed, the map's size and cell, the flat start.
void parse_seeded_grid(const ConfigReader& r, TerrainSpec& t) {
  const double seed = r.non_negative("seed");
  t.seed = static_cast<std::uint64_t>(seed);
  if (static_cast<double>(t.seed) != seed) r.fail("seed", "must be a whole number");
  if (r.has("size")) t.half_size = 0.5 * r.positive("size");
  if (r.has("cell")) t.cell = r.positive("cell");
  if (r.has("flat_radius")) t.flat_radius = r.non_negative("flat_radius");
}

TerrainSpec parse_terrain(const ConfigReader& s, const std::string& base_dir, std::vector<ConfigFile>& files) {
  TerrainSpec t;
  if (!s.has("terrain")) return t;
  const ConfigReader r = s.child("terrain");
  const std::string type = r.text("type");
  if (type == "flat") {
    t.kind = TerrainKind::Flat;
  } else if (type == "rough") {
    t.kind = TerrainKind::Rough;
    parse_seeded_grid(r, t);
    t.amplitude = r.non_negative("amplitude");
    t.wavelength = r.positive("wavelength");
    if (t.wavelength < 2 * t.cell) r.fail("wavelength", "must be at least two cells");
  } else if (type == "blocks") {
    t.kind = TerrainKind::Blocks;
    parse_seeded_grid(r, t);
    t.block_size = r.positive("block_size");
    t.block_height = r.non_negative("block_height");
    t.block_tilt_deg = r.non_negative("block_tilt_deg");
    if (t.block_tilt_deg >= 45.0) r.fail("block_tilt_deg", "must be below 45");
    if (t.block_size < 2 * t.cell) r.fail("block_size", "must be at least two cells");
  } else if (type == "file") {
    t.kind = TerrainKind::File;
    if (r.has("cell")) t.cell = r.positive("cell");
    const ConfigFile f = read_named(r, "file", base_dir);
    t.file = f.name;
    files.push_back(f);
  } else {
    r.fail("type", "unknown terrain type '" + type + "' (expected flat, rough, blocks or file)");
  }
  return t;
}

}  // namespace

const char* to_string(TimingMode m) { return m == TimingMode::Lockstep ? "lockstep" : "realtime"; }

PlantConfig Scenario::plant_config() const { return make_plant_config(robot, arm, payload_kg, regime, terrain); }

std::vector<std::string> Scenario::config_paths() const {
  std::vector<std::string> paths = {file.name, robot_file.name, arm_file.name};
  for (const ConfigFile& f : other_files) paths.push_back(f.name);
  return paths;
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& source, const std::string& base_dir) {
  Scenario sc;
  sc.file = {source, yaml_text};
  const ConfigReader doc(yaml_text, source);
  doc.allow("checks");  // the checks' thresholds (checks/), beside `scenario:` or inside it
  const ConfigReader s = doc.child("scenario");
  s.allow("checks");
  sc.name = s.text("name");
  sc.robot_file = read_named(s, "robot", base_dir);
  sc.arm_file = read_named(s, "arm", base_dir);
  sc.robot = parse_robot_config(sc.robot_file.text, sc.robot_file.name);
  sc.arm = parse_arm_config(sc.arm_file.text, sc.arm_file.name);
  sc.payload_kg = s.non_negative("payload");
  sc.regime = parse_regime(s.text("regime"), source, s.path("regime"));
  try {
    const ArmSetup setup = make_arm_setup(sc.arm, sc.payload_kg, sc.regime);
    (void)setup;
  } catch (const std::exception& e) {
    s.fail("payload", e.what());
  }
  {
    const ConfigFile f = read_named(s, "controller", base_dir);
    sc.controller_config = f.name;
    sc.other_files.push_back(f);
  }
  if (s.has("observer")) {  // the zimp-observer config a session runs (controller/ reads it)
    const ConfigFile f = read_named(s, "observer", base_dir);
    sc.observer_config = f.name;
    sc.other_files.push_back(f);
  }
  if (s.has("gait")) {
    const ConfigFile f = read_named(s, "gait", base_dir);
    parse_gait_config(f.text, f.name);
    sc.gait_config = f.name;
    sc.other_files.push_back(f);
  }
  sc.forward_speed = s.number_or("forward_speed", 0.0);
  sc.walk_start = s.has("walk_start") ? s.non_negative("walk_start") : 1.0;
  if (s.has("commands")) {
    if (sc.forward_speed != 0.0) s.fail("commands", "give either commands or forward_speed, not both");
    for (const ConfigReader& c : s.child("commands").items()) {
      VelocityCommand vc{c.non_negative("start"), c.vec3("velocity")};
      if (!sc.commands.empty() && vc.start < sc.commands.back().start) c.fail("start", "commands must be in time order");
      sc.commands.push_back(vc);
    }
  } else if (sc.forward_speed != 0.0) {
    sc.commands.push_back({sc.walk_start, Vec3(sc.forward_speed, 0, 0)});
  }
  if (s.has("ee_reference")) sc.ee_reference = parse_ee_reference(s.child("ee_reference"));
  sc.terrain = parse_terrain(s, base_dir, sc.other_files);
  if (s.has("disturbances")) {
    for (const ConfigReader& d : s.child("disturbances").items()) sc.disturbances.push_back(parse_disturbance(d));
  }
  sc.duration = s.positive("duration");
  const std::string timing = s.text_or("timing", "lockstep");
  if (timing == "lockstep") {
    sc.timing = TimingMode::Lockstep;
  } else if (timing == "realtime") {
    sc.timing = TimingMode::Realtime;
  } else {
    s.fail("timing", "unknown timing mode '" + timing + "' (expected lockstep or realtime)");
  }
  if (s.has("noise")) {
    const ConfigReader n = s.child("noise");
    const double seed = n.non_negative("seed");
    sc.noise.seed = static_cast<std::uint64_t>(seed);
    if (static_cast<double>(sc.noise.seed) != seed) n.fail("seed", "must be a whole number");
    sc.noise.joint_position = n.number_or("joint_position", 0.0);
    sc.noise.joint_velocity = n.number_or("joint_velocity", 0.0);
    sc.noise.gyro = n.number_or("gyro", 0.0);
    sc.noise.accelerometer = n.number_or("accelerometer", 0.0);
    for (const char* k : {"joint_position", "joint_velocity", "gyro", "accelerometer"}) {
      if (n.number_or(k, 0.0) < 0) n.fail(k, "must be >= 0");
    }
  }
  doc.reject_unknown_keys();
  return sc;
}

std::vector<teleop_t> scheduled_teleop(const std::vector<VelocityCommand>& commands, std::size_t& next, double now,
                                       std::int64_t utime, std::int64_t& seq) {
  std::vector<teleop_t> out;
  while (next < commands.size() && commands[next].start <= now + 1e-9) {
    const VelocityCommand& c = commands[next++];
    teleop_t t{};
    t.utime = utime;
    t.seq = seq++;
    t.command = c.velocity.isZero() ? teleop_t::COMMAND_STOP : teleop_t::COMMAND_START;
    for (int i = 0; i < 3; ++i) t.base_velocity[i] = c.velocity[i];
    t.ee_reference_active = false;
    out.push_back(t);
  }
  return out;
}

Scenario load_scenario(const std::string& path) {
  const ConfigFile file = read_config_file(path);
  return parse_scenario(file.text, file.name, fs::path(path).parent_path().string());
}

}  // namespace zimp::sim
