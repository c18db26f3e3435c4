#pragma once
// `zimp operator`, the operator's terminal beside a live session: what the robot, the controller
// and the recorder are doing (mode, tilt, the plan's margin, the supervisor's faults, the events,
// the recorder's status) and the keyboard: s start, x stop, e or space e-stop, q quit. The pure
// part: the status the bus's messages make, its one-line rendering, and the ZIMP_TELEOP a key
// sends. The terminal and the bus are src/operator_verb.cpp's.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "zimp/aliengo_command_t.hpp"
#include "zimp/aliengo_state_t.hpp"
#include "zimp/event_t.hpp"
#include "zimp/plan_t.hpp"
#include "zimp/teleop_t.hpp"

namespace zimp::deploy {

struct OperatorStatus {
  int64_t state_utime = -1;  // the last ALIENGO_STATE's; the time a key's ZIMP_TELEOP carries
  double roll_deg = 0.0, pitch_deg = 0.0, base_height_m = 0.0;
  int mode = -1;                        // the last ALIENGO_COMMAND's, -1 before one
  std::optional<double> plan_margin_m;  // the last ZIMP_PLAN's first node
  long events = 0;
  std::string last_event;               // "zimp-bridge supervisor_fault: stale_command ..."
  std::string fault;                    // the last supervisor_fault's text, empty while none
  long teleop_sent = 0;
  int64_t teleop_seq = 0;
  // The recorder's (ZIMP_RECORDER): its last status text, whether it stopped on its own, and how
  // long since it last spoke (set by the terminal from its own clock; it has no common one).
  std::string recorder;
  bool recorder_stopped = false;
  double recorder_silent_s = 0.0;
};

// A recorder that has not spoken for this long is shown as silent (it speaks once a second).
inline constexpr double kRecorderSilentAfterS = 3.0;

void observe_state(OperatorStatus& s, const aliengo_state_t& m);
void observe_command(OperatorStatus& s, const aliengo_command_t& m);
void observe_plan(OperatorStatus& s, const plan_t& m);
void observe_event(OperatorStatus& s, const event_t& m);
void observe_recorder(OperatorStatus& s, const event_t& m);

// "t 12.34 s | WALK | roll 1.2 pitch -0.4 deg | z 0.35 m | margin 0.062 m | events 3: ... | FAULT ...
//  | rec 1234 events, 5.6 MB, 0 dropped, 0 missing" (or "rec: no status", "REC STOPPED ...", "... (silent 4 s)")
std::string status_line(const OperatorStatus& s);

// What a key asks for; `velocity` is START's (forward, lateral m/s, yaw rate rad/s).
enum class OperatorKey { None, Start, Stop, Estop, Quit };
OperatorKey operator_key(char c);

// The ZIMP_TELEOP of a start, stop or e-stop key (numbered, at the last state's utime); nullopt
// for the others.
std::optional<teleop_t> teleop_for(OperatorStatus& s, OperatorKey key, const Eigen::Vector3d& velocity);

}  // namespace zimp::deploy
