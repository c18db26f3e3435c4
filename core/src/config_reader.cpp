#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

#include "zimp/core/config.hpp"

namespace zimp {
namespace {

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  return n.IsSequence() ? "a list" : "a mapping";
}

}  // namespace

ConfigReader::ConfigReader(const std::string& yaml_text, std::string source) : source_(std::move(source)) {
  try {
    node_ = std::make_shared<YAML::Node>(YAML::Load(yaml_text));
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_, "(yaml)", "malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!node_->IsMap()) throw ConfigError(source_, "(top level)", "expected a mapping, got " + describe(*node_));
}

ConfigReader::ConfigReader(std::shared_ptr<YAML::Node> node, std::string source, std::string path)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {}

std::string ConfigReader::path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void ConfigReader::fail(const std::string& key, const std::string& problem) const {
  throw ConfigError(source_, key.empty() ? path_ : path(key), problem);
}

bool ConfigReader::has(const std::string& key) const { return node_->IsMap() && (*node_)[key].IsDefined() && !(*node_)[key].IsNull(); }

ConfigReader ConfigReader::child(const std::string& key) const {
  if (!has(key)) fail(key, "missing");
  auto n = std::make_shared<YAML::Node>((*node_)[key]);
  return ConfigReader(n, source_, path(key));
}

std::vector<ConfigReader> ConfigReader::items() const {
  if (!node_->IsSequence()) fail("", "expected a list, got " + describe(*node_));
  std::vector<ConfigReader> out;
  for (std::size_t i = 0; i < node_->size(); ++i) {
    out.push_back(ConfigReader(std::make_shared<YAML::Node>((*node_)[i]), source_, path_ + "[" + std::to_string(i) + "]"));
  }
  return out;
}

std::vector<std::string> ConfigReader::keys() const {
  if (!node_->IsMap()) fail("", "expected a mapping, got " + describe(*node_));
  std::vector<std::string> out;
  for (const auto& kv : *node_) out.push_back(kv.first.as<std::string>());
  return out;
}

double ConfigReader::number(const std::string& key) const {
  if (!has(key)) fail(key, "missing");
  const YAML::Node n = (*node_)[key];
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) fail(key, "expected a number, got " + describe(n));
  if (!std::isfinite(v)) fail(key, "must be finite (got " + n.Scalar() + ")");
  return v;
}

double ConfigReader::positive(const std::string& key) const {
  const double v = number(key);
  if (!(v > 0)) fail(key, "must be > 0 (got " + (*node_)[key].Scalar() + ")");
  return v;
}

double ConfigReader::non_negative(const std::string& key) const {
  const double v = number(key);
  if (v < 0) fail(key, "must be >= 0 (got " + (*node_)[key].Scalar() + ")");
  return v;
}

double ConfigReader::number_or(const std::string& key, double fallback) const { return has(key) ? number(key) : fallback; }

std::string ConfigReader::text(const std::string& key) const {
  if (!has(key)) fail(key, "missing");
  const YAML::Node n = (*node_)[key];
  if (!n.IsScalar()) fail(key, "expected text, got " + describe(n));
  return n.Scalar();
}

std::string ConfigReader::text_or(const std::string& key, const std::string& fallback) const { return has(key) ? text(key) : fallback; }

bool ConfigReader::flag_or(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  bool v = false;
  if (!YAML::convert<bool>::decode((*node_)[key], v)) fail(key, "expected true or false, got " + describe((*node_)[key]));
  return v;
}

std::vector<double> ConfigReader::numbers(const std::string& key) const {
  if (!has(key)) fail(key, "missing");
  const YAML::Node n = (*node_)[key];
  if (!n.IsSequence()) fail(key, "expected a list of numbers, got " + describe(n));
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v = 0.0;
    const std::string field = key + "[" + std::to_string(i) + "]";
    if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], v)) fail(field, "expected a number, got " + describe(n[i]));
    if (!std::isfinite(v)) fail(field, "must be finite (got " + n[i].Scalar() + ")");
    out.push_back(v);
  }
  return out;
}

Vec3 ConfigReader::vec3(const std::string& key) const {
  const std::vector<double> v = numbers(key);
  if (v.size() != 3) fail(key, "expected 3 numbers, got " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

Vec3 ConfigReader::positive_vec3(const std::string& key) const {
  const Vec3 v = vec3(key);
  for (int i = 0; i < 3; ++i) {
    if (!(v[i] > 0)) {
      std::ostringstream got;
      got << v[i];
      fail(key + "[" + std::to_string(i) + "]", "must be > 0 (got " + got.str() + ")");
    }
  }
  return v;
}

Vec3 ConfigReader::non_negative_vec3(const std::string& key) const {
  const Vec3 v = vec3(key);
  for (int i = 0; i < 3; ++i) {
    if (v[i] < 0) {
      std::ostringstream got;
      got << v[i];
      fail(key + "[" + std::to_string(i) + "]", "must be >= 0 (got " + got.str() + ")");
    }
  }
  return v;
}

}  // namespace zimp
