#pragma once
// Walking memory: gait clock, commanded velocity, swing legs and the current MPC plan.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "zimp/controller/body_state.hpp"
#include "zimp/controller/gait.hpp"
#include "zimp/controller/mpc_problem.hpp"
#include "zimp/controller/srbd_mpc.hpp"
#include "zimp/input_ref_t.hpp"

namespace zimp::controller {

struct SwingLeg {
  bool swinging = false;
  Vec3 liftoff = Vec3::Zero();   // foot centre at lift-off, world
  Vec3 foothold = Vec3::Zero();  // planned foot centre at touchdown, world
};

struct CurrentPlan {
  bool valid = false;
  double time = 0.0;              // s, when it was solved (node 0)
  int64_t utime = 0;
  int64_t seq = -1;               // its ZIMP_PLAN seq
  MpcTrajectory trajectory;
  std::vector<Contacts> contacts;  // per node
};

// What a plan's tick knew when it asked for the plan: the plan message and the plan itself are
// made from it and the solution, in that tick (mpc.apply_after_ticks 0) or d ticks later.
struct PlanAsked {
  SrbdState x0;
  std::vector<SrbdStage> stages;
  double time = 0.0;   // s, of the tick that asked (the plan's node 0)
  int64_t utime = 0;
  int64_t seq = -1;    // its ZIMP_PLAN seq
  std::vector<input_ref_t> refs;  // what the plan was computed from
  Eigen::VectorXd problem_x0;     // the problem's start state (the ARMPC's holds the measured arm)
};

// A plan asked for and not applied yet (mpc.apply_after_ticks > 0).
struct PendingPlan {
  PlanAsked asked;
  int ticks = 0;  // walking ticks since it was asked for
};

struct WalkState {
  GaitClock clock;
  Vec3 velocity_target = Vec3::Zero();   // forward, lateral, yaw rate (base frame)
  Vec3 velocity_ramped = Vec3::Zero();   // the target through the acceleration ramp
  Vec2 velocity_trim = Vec2::Zero();     // heading frame: integral of ramped minus measured (xy)
  Vec3 velocity_command = Vec3::Zero();  // what the MPC tracks: ramped plus the trim
  Vec3 reference_position = Vec3::Zero();  // world, integrates the command (CoM xy, yaw in z)
  std::array<SwingLeg, kNumLegs> legs{};
  Contacts contacts{true, true, true, true};  // of the previous tick, as the tick acted on them
  // Touchdowns off the schedule (walk_contacts.hpp), per leg: the lift-off time of a swing that
  // ended early (the foot is down, the schedule still swings), and the time a scheduled
  // touchdown came without the foot down (it still reaches down).
  std::array<std::optional<double>, kNumLegs> early_swing_start{};
  std::array<std::optional<double>, kNumLegs> late_since{};
  double last_time = 0.0;                     // s, of the previous walking tick
  int64_t ticks_since_solve = 0;
  bool force_solve = false;                   // solve at the next tick (after a start)
  CurrentPlan plan;
  std::optional<PendingPlan> pending_plan;
  int solver_failures = 0;
  int late_solves = 0;  // consecutive solves over safety.solve_deadline_s
  // A command that needs another leg sequence (GaitClock::direction: backward after forward,
  // sideways...): the gait stops, and walking starts again with it from four feet down.
  std::optional<Vec3> restart_velocity;
};

}  // namespace zimp::controller
