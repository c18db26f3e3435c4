#pragma once
// `zimp live`'s checks (README.md "zimp live"): everything that must hold before a live session
// commands a motor, each made without commanding one. The session itself is not written yet.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace zimp::deploy {

struct LiveOptions {
  std::string controller;     // zimp-controller binary
  std::string config;         // its controller config
  std::string records_dir;    // promotion records
  std::string bridge_config;  // zimp-bridge's config
  std::string scenario;       // the sim link's scenario (zimp-sim in realtime as the robot)
  std::string link = "sim";   // sim | unitree
};

struct LiveCheck {
  std::string name;    // "promotion", "controller_config", "bridge_config", "robot_link", "clock"
  bool ok = false;
  std::string detail;  // one line
};

struct LiveReport {
  std::vector<LiveCheck> checks;
  bool promoted = false;        // the promotion check passed
  std::string promote_command;  // what to run when it did not
  bool ok() const;
  nlohmann::json to_json() const;
};

// Every check, in order; a failing one does not stop the others (the operator sees them all).
// InputError only for what makes the checks themselves impossible (a corrupt promotion record,
// a controller binary or config that does not exist).
LiveReport run_live_checks(const LiveOptions& o);

}  // namespace zimp::deploy
