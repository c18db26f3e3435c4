#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "zimp/core/config.hpp"

namespace zimp {
namespace {

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  return n.IsSequence() ? "a list" : "a mapping";
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) == std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

bool below(const std::string& path, const std::string& root) {
  if (root.empty() || path == root) return true;
  return path.size() > root.size() && path.compare(0, root.size(), root) == 0 && (path[root.size()] == '.' || path[root.size()] == '[');
}

}  // namespace

std::string nearest_name(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(name, c);
    if (d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  // Near enough to be a typo: a third of the name's letters (at least two) wrong.
  return best_distance <= std::max<std::size_t>(2, name.size() / 3) ? best : std::string();
}

struct ConfigReader::Known {
  std::vector<std::pair<std::string, std::shared_ptr<YAML::Node>>> mappings;  // in the order read
  std::map<std::string, std::set<std::string>> asked;                         // mapping path -> keys
};

ConfigReader::ConfigReader(const std::string& yaml_text, std::string source)
    : source_(std::move(source)), known_(std::make_shared<Known>()) {
  try {
    node_ = std::make_shared<YAML::Node>(YAML::Load(yaml_text));
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_, "(yaml)", "malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!node_->IsMap()) throw ConfigError(source_, "(top level)", "expected a mapping, got " + describe(*node_));
  known_->mappings.emplace_back(path_, node_);
}

ConfigReader::ConfigReader(std::shared_ptr<YAML::Node> node, std::string source, std::string path, std::shared_ptr<Known> known)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)), known_(std::move(known)) {
  if (!node_->IsMap()) return;
  for (const auto& [p, n] : known_->mappings) {
    if (p == path_) return;
  }
  known_->mappings.emplace_back(path_, node_);
}

void ConfigReader::mark(const std::string& key) const { known_->asked[path_].insert(key); }

void ConfigReader::fail_missing(const std::string& key) const {
  // A key that is not there, beside one nobody asked for that is a misspelling of it: the
  // misspelling is the error ("scenario.regim: unknown key, did you mean regime?").
  if (node_->IsMap()) {
    const std::set<std::string>& asked = known_->asked[path_];
    for (const auto& kv : *node_) {
      const std::string other = kv.first.as<std::string>();
      if (other != key && !asked.count(other) && nearest_name(other, {key}) == key) {
        throw ConfigError(source_, path(other), "unknown key, did you mean " + key + "?");
      }
    }
  }
  fail(key, "missing");
}

void ConfigReader::allow(const std::string& key) const { mark(key); }

void ConfigReader::reject_unknown_keys() const {
  for (const auto& [p, node] : known_->mappings) {
    if (!below(p, path_)) continue;
    const std::set<std::string>& asked = known_->asked[p];
    for (const auto& kv : *node) {
      const std::string key = kv.first.as<std::string>();
      if (asked.count(key)) continue;
      const std::string near = nearest_name(key, std::vector<std::string>(asked.begin(), asked.end()));
      std::string known_list;
      for (const std::string& k : asked) known_list += (known_list.empty() ? "" : ", ") + k;
      throw ConfigError(source_, p.empty() ? key : p + "." + key,
                        near.empty() ? "unknown key (known here: " + known_list + ")" : "unknown key, did you mean " + near + "?");
    }
  }
}

std::string ConfigReader::path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void ConfigReader::fail(const std::string& key, const std::string& problem) const {
  throw ConfigError(source_, key.empty() ? path_ : path(key), problem);
}

bool ConfigReader::has(const std::string& key) const {
  mark(key);
  return node_->IsMap() && (*node_)[key].IsDefined() && !(*node_)[key].IsNull();
}

ConfigReader ConfigReader::child(const std::string& key) const {
  if (!has(key)) fail_missing(key);
  // A section written as a number would otherwise read as one whose every key is missing.
  if ((*node_)[key].IsScalar()) fail(key, "expected a mapping, got " + describe((*node_)[key]));
  auto n = std::make_shared<YAML::Node>((*node_)[key]);
  return ConfigReader(n, source_, path(key), known_);
}

std::vector<ConfigReader> ConfigReader::items() const {
  if (!node_->IsSequence()) fail("", "expected a list, got " + describe(*node_));
  std::vector<ConfigReader> out;
  for (std::size_t i = 0; i < node_->size(); ++i) {
    out.push_back(ConfigReader(std::make_shared<YAML::Node>((*node_)[i]), source_, path_ + "[" + std::to_string(i) + "]", known_));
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
  if (!has(key)) fail_missing(key);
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
  if (!has(key)) fail_missing(key);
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
  if (!has(key)) fail_missing(key);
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
