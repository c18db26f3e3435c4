#pragma once
// Reading config files: the one way a part opens a YAML file. The file is read here and its text
// parsed by core's key-checked ConfigReader (core/ never opens a file), so every error names the
// file and the field, and an unknown key is an error naming the nearest known one.

#include <string>
#include <vector>

#include "zimp/core/config.hpp"
#include "zimp/core/params.hpp"

namespace zimp {

// A config file as named, with its text (sessions record both).
struct ConfigFile {
  std::string name;
  std::string text;
};

// InputError "PATH: cannot read (reason)" when the file cannot be read.
ConfigFile read_config_file(const std::string& path);
// The file's top-level mapping, for a part's own parser. ConfigError on bad YAML.
ConfigReader open_config(const ConfigFile& file);

// The files a config names, in turn: every string in it that is the path of an existing file
// relative to its folder (or absolute), and, for YAML files, what they name. Each once, as named
// (the naming file's folder joined with the string, lexically normalised: relative when the
// config's path is), in the order of their absolute paths; the config itself left out.
// InputError when one of the YAML files is not YAML.
std::vector<std::string> config_files_named_by(const std::string& config_path);

// The files in order, each once (by absolute path), then what each names in turn: what a session
// records, so that its replay finds every file where the configs say.
std::vector<std::string> configs_and_what_they_name(const std::vector<std::string>& config_paths);

RobotParams load_robot_config(const std::string& path);
ArmParams load_arm_config(const std::string& path);
GaitParams load_gait_config(const std::string& path);

}  // namespace zimp
