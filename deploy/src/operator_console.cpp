#include "zimp/deploy/operator_console.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace zimp::deploy {
namespace {

const char* mode_name(int mode) {
  switch (mode) {
    case aliengo_command_t::MODE_STAND: return "STAND";
    case aliengo_command_t::MODE_WALK: return "WALK";
    case aliengo_command_t::MODE_DAMPING: return "DAMPING";
    case aliengo_command_t::MODE_STOP: return "STOP";
    case aliengo_command_t::MODE_HOLD: return "HOLD";
    default: return "no command yet";
  }
}

// Rounded to one decimal the way it is shown, without a "-0.0".
double one_decimal(double v) { return std::round(v * 10.0) / 10.0 + 0.0; }

}  // namespace

void observe_state(OperatorStatus& s, const aliengo_state_t& m) {
  const Eigen::Quaterniond q(m.base_orientation[0], m.base_orientation[1], m.base_orientation[2], m.base_orientation[3]);
  if (!std::isfinite(q.norm()) || q.norm() < 0.5) return;  // a state the terminal cannot show; the bridge says why
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  s.state_utime = m.utime;
  s.roll_deg = std::atan2(r(2, 1), r(2, 2)) * 180.0 / M_PI;
  s.pitch_deg = std::asin(std::clamp(-r(2, 0), -1.0, 1.0)) * 180.0 / M_PI;
  s.base_height_m = m.base_position[2];
}

void observe_command(OperatorStatus& s, const aliengo_command_t& m) { s.mode = m.mode; }

void observe_plan(OperatorStatus& s, const plan_t& m) {
  if (m.n_nodes > 0 && std::isfinite(m.margin[0])) s.plan_margin_m = m.margin[0];
}

void observe_event(OperatorStatus& s, const event_t& m) {
  ++s.events;
  s.last_event = m.source + " " + m.kind + (m.text.empty() ? "" : ": " + m.text);
  if (m.kind == "supervisor_fault") s.fault = m.text;
}

void observe_recorder(OperatorStatus& s, const event_t& m) {
  s.recorder = m.text;
  s.recorder_stopped = m.kind == "recorder_stopped";
  s.recorder_silent_s = 0.0;
}

std::string status_line(const OperatorStatus& s) {
  std::ostringstream o;
  o << std::fixed;
  if (s.state_utime < 0) {
    o << "waiting for ALIENGO_STATE";
  } else {
    o << "t " << std::setprecision(2) << 1e-6 * static_cast<double>(s.state_utime) << " s | " << mode_name(s.mode)
      << " | roll " << std::setprecision(1) << one_decimal(s.roll_deg) << " pitch " << one_decimal(s.pitch_deg) << " deg | z " << std::setprecision(2)
      << s.base_height_m << " m";
  }
  if (s.plan_margin_m) o << " | margin " << std::setprecision(3) << *s.plan_margin_m << " m";
  o << " | events " << s.events;
  if (!s.last_event.empty()) o << ": " << s.last_event;
  if (!s.fault.empty()) o << " | FAULT " << s.fault;
  if (s.teleop_sent > 0) o << " | sent " << s.teleop_sent;
  if (s.recorder.empty()) {
    o << " | rec: no status";  // nothing says the session is being recorded
  } else {
    o << (s.recorder_stopped ? " | REC STOPPED " : " | rec ") << s.recorder;
    if (s.recorder_silent_s > kRecorderSilentAfterS) o << " (silent " << std::setprecision(0) << s.recorder_silent_s << " s)";
  }
  return o.str();
}

OperatorKey operator_key(char c) {
  switch (c) {
    case 's': return OperatorKey::Start;
    case 'x': return OperatorKey::Stop;
    case 'e':
    case ' ': return OperatorKey::Estop;
    case 'q': return OperatorKey::Quit;
    default: return OperatorKey::None;
  }
}

std::optional<teleop_t> teleop_for(OperatorStatus& s, OperatorKey key, const Eigen::Vector3d& velocity) {
  teleop_t t{};
  switch (key) {
    case OperatorKey::Start: t.command = teleop_t::COMMAND_START; break;
    case OperatorKey::Stop: t.command = teleop_t::COMMAND_STOP; break;
    case OperatorKey::Estop: t.command = teleop_t::COMMAND_ESTOP; break;
    default: return std::nullopt;
  }
  t.utime = std::max<int64_t>(s.state_utime, 0);
  t.seq = s.teleop_seq++;
  if (key == OperatorKey::Start) {
    for (int i = 0; i < 3; ++i) t.base_velocity[i] = velocity[i];
  }
  t.ee_reference_active = false;
  ++s.teleop_sent;
  return t;
}

}  // namespace zimp::deploy
