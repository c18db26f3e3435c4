#pragma once
// Parameters from YAML text. core/ does no I/O: callers read the file and pass its text and name,
// so that every error names the file and the field ("arm.yaml: arm.stiffness[1]: must be > 0").

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "zimp/core/params.hpp"

namespace YAML {
class Node;
}

namespace zimp {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string source, std::string field, const std::string& problem)
      : std::runtime_error(source + ": " + field + ": " + problem), source_(std::move(source)), field_(std::move(field)) {}
  const std::string& source() const { return source_; }
  const std::string& field() const { return field_; }

 private:
  std::string source_;
  std::string field_;
};

RobotParams parse_robot_config(const std::string& yaml_text, const std::string& source);
ArmParams parse_arm_config(const std::string& yaml_text, const std::string& source);
// The arm as a config in the links-written-out form (17 significant digits: parse_arm_config
// reads back the same numbers), for `zimp analyze identify --write-arm`.
std::string arm_config_yaml(const ArmParams& arm);

// A number as text that reads back to the same double (17 significant digits, "3" for 3.0): what
// a config, a model or a command line written by the program says.
std::string exact_number_text(double v);
GaitParams parse_gait_config(const std::string& yaml_text, const std::string& source);

ArmRegime parse_regime(const std::string& name, const std::string& source, const std::string& field);
GaitType parse_gait_type(const std::string& name, const std::string& source, const std::string& field);
const char* to_string(GaitType g);

// Reads typed, validated values from a YAML tree, naming the field path in every error.
// Other folders' parsers (scenarios, controller gains, thresholds, campaigns) use it too.
//
// Every key a parser asks about (any accessor, has() included) is known; reject_unknown_keys()
// then fails on the first key of the mappings read that nobody asked about, with the nearest
// known one: "s.yaml: scenario.regim: unknown key, did you mean regime?". A parser calls it
// when it has read its file (or its section), so a misspelt key never silently keeps a default.
class ConfigReader {
 public:
  ConfigReader(const std::string& yaml_text, std::string source);  // throws ConfigError on bad YAML
  ConfigReader(const ConfigReader&) = default;

  ConfigReader child(const std::string& key) const;  // required mapping entry
  bool has(const std::string& key) const;
  std::vector<ConfigReader> items() const;  // a required sequence
  std::vector<std::string> keys() const;    // a mapping's keys in order (they stay unknown until asked about)

  double number(const std::string& key) const;  // finite
  double positive(const std::string& key) const;
  double non_negative(const std::string& key) const;
  double number_or(const std::string& key, double fallback) const;
  std::string text(const std::string& key) const;
  std::string text_or(const std::string& key, const std::string& fallback) const;
  bool flag_or(const std::string& key, bool fallback) const;
  Vec3 vec3(const std::string& key) const;
  Vec3 positive_vec3(const std::string& key) const;
  Vec3 non_negative_vec3(const std::string& key) const;
  std::vector<double> numbers(const std::string& key) const;

  // Marks a key known without reading it: a section another part reads (checks' `checks:` in a
  // scenario), or one read by other means.
  void allow(const std::string& key) const;
  // ConfigError for the first key, in this mapping or the mappings read below it, that no
  // accessor asked about.
  void reject_unknown_keys() const;

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  const std::string& source() const { return source_; }
  std::string path(const std::string& key) const;

 private:
  struct Known;  // per document: the mappings read and the keys asked of each
  ConfigReader(std::shared_ptr<YAML::Node> node, std::string source, std::string path, std::shared_ptr<Known> known);
  void mark(const std::string& key) const;
  [[noreturn]] void fail_missing(const std::string& key) const;
  std::shared_ptr<YAML::Node> node_;
  std::string source_;
  std::string path_;
  std::shared_ptr<Known> known_;
};

// The name in `candidates` nearest to `name` (edit distance), when it is near enough to be a
// misspelling of it; empty otherwise.
std::string nearest_name(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace zimp
