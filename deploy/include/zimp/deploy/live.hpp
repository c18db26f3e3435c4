#pragma once
// `zimp live`'s checks (README.md "zimp live"): everything that must hold before a live session
// commands a motor, each made without commanding one (the session: live_session.hpp).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace zimp::deploy {

struct LiveOptions {
  std::string controller;     // zimp-controller binary
  std::string config;         // its controller config
  std::string records_dir;    // promotion records
  std::string bridge_config;  // zimp-bridge's config
  // The session: robot, arm, controller and observer configs, payload, regime and duration. On
  // the sim link zimp-sim runs it in realtime as the robot; on the robot the plant's parts of it
  // (terrain, disturbances) are unused and the duration is how long the bridge commands.
  std::string scenario;
  std::string link = "sim";   // sim | unitree
  std::string unitree_config; // --link unitree: the link's YAML (datasets/configs/unitree_link.yaml)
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
