#include "zimp/deploy/bridge.hpp"

#include <filesystem>

#include "zimp/common/config_files.hpp"

namespace zimp::deploy {
namespace {

std::string relative_to(const std::string& dir, const std::string& name) {
  const std::filesystem::path p(name);
  return p.is_absolute() ? name : (std::filesystem::path(dir) / p).lexically_normal().string();
}

// A robot state not published yet, estimated, onto out.states. A state the estimator cannot use
// is not published: the controller sees the gap (its own stale-state check) and the supervisor
// the state itself (bad_state).
void estimate_and_publish(const BridgeParams& p, BridgeState& s, const aliengo_state_t& robot, BridgeOutput& out) {
  if (s.have_published && robot.seq == s.last_robot_seq) return;
  s.have_published = true;
  s.last_robot_seq = robot.seq;
  // A start without a foot on the ground puts the base at the standing height, not at 0: the
  // controller takes its first states' base height as the ground's distance (a base at z = 0
  // made it stand up, then collapse at the walk's start).
  const Vec3 start(0.0, 0.0, p.robot.standing_height);
  const auto estimate = estimator_step(p.estimator, s.estimator, robot, start);
  if (!estimate) {
    ++s.states_without_estimate;
    return;
  }
  aliengo_state_t published = with_estimate(robot, *estimate);
  published.seq = s.seq_state++;
  published.n_inputs = 1;
  published.inputs.assign(1, input_ref_t{});
  published.inputs[0].channel = channel::kRobotState;  // the link's state as the bridge numbered it
  published.inputs[0].seq = robot.seq;
  published.inputs[0].utime = robot.utime;
  out.states.push_back(std::move(published));
}

}  // namespace

BridgeParams load_bridge_config(const std::string& path) {
  const ConfigFile file = read_config_file(path);
  const ConfigReader root = open_config(file);
  const ConfigReader b = root.child("bridge");
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const std::string robot_path = relative_to(dir, b.text("robot"));
  const std::string estimator_path = relative_to(dir, b.text("estimator"));
  const std::string supervisor_path = relative_to(dir, b.text("supervisor"));
  root.reject_unknown_keys();
  BridgeParams p;
  p.robot = load_robot_config(robot_path);
  const ConfigFile estimator = read_config_file(estimator_path);
  p.estimator = parse_estimator_config(estimator.text, estimator.name, p.robot);
  const ConfigFile supervisor = read_config_file(supervisor_path);
  p.supervisor = parse_supervisor_config(supervisor.text, supervisor.name, p.robot);
  p.config_files = {path, robot_path, estimator_path, supervisor_path};
  return p;
}

event_t bridge_event(BridgeState& s, int64_t utime, const std::string& kind, const std::string& text, double value) {
  event_t e;
  e.utime = utime;
  e.seq = s.seq_event++;
  e.source = kBridgeName;
  e.kind = kind;
  e.text = text;
  e.value = value;
  e.n_inputs = 0;
  return e;
}

BridgeOutput bridge_tick(const BridgeParams& p, BridgeState& s, const BridgeInput& in) {
  BridgeOutput out;
  const aliengo_state_t* robot = in.robot;
  if (in.arrived != nullptr) {
    for (const aliengo_state_t& m : *in.arrived) estimate_and_publish(p, s, m, out);
  } else if (robot != nullptr) {
    estimate_and_publish(p, s, *robot, out);
  }

  SupervisorInput si;
  si.now_us = in.now_us;
  si.state = robot;
  si.state_received_us = in.robot_received_us;
  si.command = in.command;
  si.command_received_us = in.command_received_us;
  si.estop = in.estop;
  SupervisorOutput so = supervisor_step(p.supervisor, s.supervisor, si);
  const int64_t utime = robot != nullptr ? robot->utime : in.now_us;
  for (const SupervisorEvent& e : so.events) {
    if (e.kind == "fault") {
      out.events.push_back(bridge_event(s, utime, "supervisor_fault", e.text, e.value));
    } else {
      out.events.push_back(bridge_event(s, utime, "supervisor_mode", e.text, e.value));
    }
    if (in.command != nullptr) {  // what the controller had sent last
      event_t& ev = out.events.back();
      input_ref_t r;
      r.channel = channel::kAliengoCommand;
      r.seq = in.command->seq;
      r.utime = in.command->utime;
      ev.inputs.push_back(r);
      ev.n_inputs = 1;
    }
  }
  out.command = std::move(so.command);
  out.command.seq = s.seq_command++;
  out.mode = so.mode;
  return out;
}

}  // namespace zimp::deploy
