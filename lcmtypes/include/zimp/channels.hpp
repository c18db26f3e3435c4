#pragma once
// Channel names (stable API, DESIGN.md) and the type each carries. One place for both.

#include "zimp/aliengo_command_t.hpp"
#include "zimp/aliengo_state_t.hpp"
#include "zimp/arm_state_t.hpp"
#include "zimp/bridge_tick_t.hpp"
#include "zimp/event_t.hpp"
#include "zimp/gait_t.hpp"
#include "zimp/plan_t.hpp"
#include "zimp/session_t.hpp"
#include "zimp/sim_truth_t.hpp"
#include "zimp/teleop_t.hpp"
#include "zimp/terrain_t.hpp"
#include "zimp/wrench_t.hpp"

namespace zimp::channel {
inline constexpr const char* kSession = "ZIMP_SESSION";
inline constexpr const char* kAliengoState = "ALIENGO_STATE";
inline constexpr const char* kArmState = "ARM_STATE";
inline constexpr const char* kAliengoCommand = "ALIENGO_COMMAND";
inline constexpr const char* kPlan = "ZIMP_PLAN";
inline constexpr const char* kWrench = "ZIMP_WRENCH";
inline constexpr const char* kGait = "ZIMP_GAIT";
inline constexpr const char* kTeleop = "ZIMP_TELEOP";
inline constexpr const char* kTerrain = "ZIMP_TERRAIN";
inline constexpr const char* kEvent = "ZIMP_EVENT";
inline constexpr const char* kSimTruth = "SIM_TRUTH";
inline constexpr const char* kRecorderStatus = "ZIMP_RECORDER";  // event_t: the recorder's status (live)
// Live only, from zimp-bridge: the robot link's states as they came (before the estimator), and
// one record a loop tick (what it had in hand, what it sent): the bridge replays from them.
inline constexpr const char* kRobotState = "ZIMP_ROBOT_STATE";  // aliengo_state_t
inline constexpr const char* kBridgeTick = "ZIMP_BRIDGE_TICK";  // bridge_tick_t
}  // namespace zimp::channel

// X-macro over every published (channel, type) pair, for code that must handle all of them
// (decoders, exporters, fingerprint lists). X(channel_constant, type)
#define ZIMP_FOR_EACH_CHANNEL(X)                            \
  X(::zimp::channel::kSession, ::zimp::session_t)           \
  X(::zimp::channel::kAliengoState, ::zimp::aliengo_state_t) \
  X(::zimp::channel::kArmState, ::zimp::arm_state_t)         \
  X(::zimp::channel::kAliengoCommand, ::zimp::aliengo_command_t) \
  X(::zimp::channel::kPlan, ::zimp::plan_t)                  \
  X(::zimp::channel::kWrench, ::zimp::wrench_t)              \
  X(::zimp::channel::kGait, ::zimp::gait_t)                  \
  X(::zimp::channel::kTeleop, ::zimp::teleop_t)              \
  X(::zimp::channel::kTerrain, ::zimp::terrain_t)            \
  X(::zimp::channel::kEvent, ::zimp::event_t)                \
  X(::zimp::channel::kSimTruth, ::zimp::sim_truth_t)         \
  X(::zimp::channel::kRecorderStatus, ::zimp::event_t)     \
  X(::zimp::channel::kRobotState, ::zimp::aliengo_state_t)  \
  X(::zimp::channel::kBridgeTick, ::zimp::bridge_tick_t)
