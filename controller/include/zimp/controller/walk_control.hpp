#pragma once
// Walking: gait, footholds and swing, the nominal MPC at its rate, and the leg torque mapping.
// Called by step() (step.hpp) in Walk and Hold modes; all memory is in ControllerState::walk.

#include <vector>

#include "zimp/controller/srbd_mpc.hpp"
#include "zimp/controller/step.hpp"

namespace zimp::controller {

// The messages the walking controller may use this tick (nullptr: absent or stale).
struct WalkInputs {
  const arm_state_t* arm = nullptr;
  const wrench_t* wrench = nullptr;
  std::optional<double> last_solve_time_s;  // see ControllerInputs
  std::optional<EndEffectorTarget> ee_target;  // moved on to this tick's time
  const FinishedSolve* finished_solve = nullptr;  // see ControllerInputs
};

// Standing on four feet under the MPC, no steps (the stand's PD holds the base where it is): what
// an end-effector target needs, since only the base can move a passive arm.
void hold_with_mpc(const ControllerParams& p, ControllerState& state, const BodyState& body, double t, ControllerOutputs& out,
                   const aliengo_state_t& s);

void start_walking(const ControllerParams& p, ControllerState& state, const BodyState& body, double t, const Vec3& velocity,
                   ControllerOutputs& out, const aliengo_state_t& s);
// ZIMP_TELEOP NONE while walking: the new target, or a sequence change (start_walking).
void set_walk_velocity(const ControllerParams& p, ControllerState& state, double t, const Vec3& velocity,
                       ControllerOutputs& out, const aliengo_state_t& s);
void stop_walking(const ControllerParams& p, ControllerState& state, double t, ControllerOutputs& out,
                  const aliengo_state_t& s);
void walk_tick(const ControllerParams& p, ControllerState& state, const BodyState& body, const aliengo_state_t& s,
               const WalkInputs& in, const MpcSolver& solver, double t, ControllerOutputs& out,
               std::vector<input_ref_t>& refs);

// Leaves control for damping (latched until ZIMP_TELEOP START), with one ZIMP_EVENT saying why.
void enter_damping(ControllerState& state, ControllerOutputs& out, const aliengo_state_t& s, const SafeModeCause& cause);

// Ground height under the stance feet: mean foot-centre height minus the foot radius.
double ground_estimate(const RobotParams& robot, const BodyState& body, const Contacts& contact);

// The arm and payload's weight at their static pose (p.arm_load), world, torque about the CoM:
// the nominal MPC's fixed external wrench (zero for wrench_source none).
Disturbance static_arm_wrench(const ControllerParams& p, const BodyState& body);

// The disturbance wrench of the nominal MPC from the configured source, and the input it came
// from (channel empty when none: the static arm wrench needs no message).
Disturbance disturbance_from(const ControllerParams& p, const BodyState& body, const WalkInputs& in, input_ref_t& used);

// The velocity trim after one tick of dt: trim + gain (ramped - measured) dt, measured in the
// heading frame, each axis clipped to +-limit; zero whenever the target is zero.
Vec2 velocity_trim(const WalkParams& p, const Vec3& target, const Vec3& ramped, const Vec2& trim, const SrbdState& x_now,
                   double dt);

// The CoM-level state the MPC starts from.
SrbdState srbd_state_from(const ControllerParams& p, const BodyState& body);

}  // namespace zimp::controller
