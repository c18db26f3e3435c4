#include "zimp/deploy/unitree_low_level.hpp"

#include "zimp/common/config_files.hpp"
#include "zimp/core/config.hpp"

namespace zimp::deploy {
namespace {

int port(const ConfigReader& r, const std::string& key) {
  const double v = r.number(key);
  if (v != std::floor(v) || v < 1 || v > 65535) r.fail(key, "must be a port number, 1 to 65535");
  return static_cast<int>(v);
}

std::array<double, kNumLegs> per_foot(const ConfigReader& r, const std::string& key, bool positive) {
  const std::vector<double> v = r.numbers(key);
  if (v.size() != kNumLegs) r.fail(key, "must list 4 values, FR, FL, RR, RL");
  std::array<double, kNumLegs> out{};
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    if (positive && !(v[i] > 0)) r.fail(key + "[" + std::to_string(i) + "]", "must be > 0");
    out[i] = v[i];
  }
  return out;
}

}  // namespace

UnitreeLinkParams parse_unitree_link_config(const std::string& yaml_text, const std::string& source) {
  const ConfigReader root(yaml_text, source);
  const ConfigReader u = root.child("unitree_link");
  UnitreeLinkParams p;
  p.robot_ip = u.text("robot_ip");
  p.local_port = port(u, "local_port");
  p.robot_port = port(u, "robot_port");
  const double level = u.number("power_protect_level");
  if (level != std::floor(level) || level < 0 || level > 10) u.fail("power_protect_level", "must be 0 (off) or 1 to 10");
  p.power_protect_level = static_cast<int>(level);
  p.foot_force_offset = per_foot(u, "foot_force_offset", false);
  p.foot_force_scale = per_foot(u, "foot_force_scale", true);
  p.contact_force_n = u.positive("contact_force_n");
  root.reject_unknown_keys();
  return p;
}

UnitreeLinkParams load_unitree_link_config(const std::string& path) {
  const ConfigFile file = read_config_file(path);
  return parse_unitree_link_config(file.text, file.name);
}

}  // namespace zimp::deploy
