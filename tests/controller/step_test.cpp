// The controller step: stand, the safe mode (NaN, bad quaternion, stale, out of order, fall,
// solver failure) and the inputs every command names.
#include <gtest/gtest.h>

#include <cmath>

#include "controller_fixtures.hpp"
#include "zimp/channels.hpp"
#include "zimp/controller/ipopt_solver.hpp"
#include "zimp/core/whole_body.hpp"
#include "zimp/controller/step.hpp"
#include "zimp/controller/walk_control.hpp"

namespace zimp::controller {
namespace {

constexpr int64_t kTick = 2000;  // us, 500 Hz

class FailingSolver final : public MpcSolver {
 public:
  SolveResult solve(const MpcProblem&, const WarmStart&) const override {
    SolveResult r;
    r.status = SolveStatus::Failed;
    r.message = "test failure";
    return r;
  }
  std::string name() const override { return "failing"; }
};

bool has_event(const ControllerOutputs& out, const std::string& kind, const std::string& text_part = "") {
  for (const event_t& e : out.events) {
    if (e.kind == kind && e.text.find(text_part) != std::string::npos) return true;
  }
  return false;
}

bool names_input(const aliengo_command_t& c, const std::string& channel, int64_t seq) {
  for (const input_ref_t& r : c.inputs) {
    if (r.channel == channel && r.seq == seq) return true;
  }
  return false;
}

class StepTest : public ::testing::Test {
 protected:
  ControllerParams p = test::stock_controller();
  ControllerState state;
  IpoptMpcSolver solver;
  int64_t seq = 0;

  ControllerOutputs tick(aliengo_state_t s, const ControllerInputs& extra = {}) {
    ControllerInputs in = extra;
    in.state = &s;
    return step(p, state, in, solver);
  }
  aliengo_state_t next() {
    const int64_t k = seq++;
    return test::standing_state(p.robot, k, 1'000'000 + k * kTick);
  }
  // Every command finite, a safe_mode event for `cause` on the way, and damping at the end.
  static void expect_ends_damped_by(const std::vector<ControllerOutputs>& outs, const std::string& cause) {
    bool damped = false;
    for (const auto& o : outs) {
      EXPECT_TRUE(command_is_finite(o.command));
      damped = damped || has_event(o, "safe_mode", cause);
    }
    EXPECT_TRUE(damped) << cause;
    EXPECT_EQ(outs.back().command.mode, int8_t{aliengo_command_t::MODE_DAMPING});
  }
  // ZIMP_TELEOP START at 0.1 m/s: how the walking tests begin.
  teleop_t start = [] {
    teleop_t t{};
    t.seq = 1;
    t.command = teleop_t::COMMAND_START;
    t.base_velocity[0] = 0.1;
    return t;
  }();
  // From a fresh state: START, then 0.1 s into the first swing (front left, phase 0 of the
  // back-diagonal crawl, start_delay_s after the start): that tick's outputs.
  ControllerOutputs walk_into_first_swing() {
    state = ControllerState{};
    seq = 0;
    ControllerInputs in;
    in.teleop = &start;
    tick(next(), in);
    ControllerOutputs out;
    const int ticks = static_cast<int>((p.walk.start_delay_s + 0.1) * 500);
    for (int k = 0; k < ticks; ++k) out = tick(next());
    return out;
  }
  void expect_damping(const ControllerOutputs& out) {
    EXPECT_EQ(out.command.mode, int8_t{aliengo_command_t::MODE_DAMPING});
    EXPECT_TRUE(command_is_finite(out.command));
    for (int i = 0; i < 12; ++i) {
      EXPECT_EQ(out.command.kp[i], 0.0);
      EXPECT_EQ(out.command.tau_ff[i], 0.0);
      EXPECT_GT(out.command.kd[i], 0.0);
    }
  }
};

TEST_F(StepTest, StandsTowardTheStandingPoseAndNamesTheState) {
  ControllerOutputs out;
  for (int k = 0; k < 600; ++k) out = tick(next());  // past the 1 s ramp
  EXPECT_EQ(out.command.mode, int8_t{aliengo_command_t::MODE_STAND});
  for (int i = 0; i < 12; ++i) {
    EXPECT_NEAR(out.command.q_des[i], p.robot.standing_joints[i % 3], 1e-9);
    EXPECT_EQ(out.command.kp[i], p.stand.gains.kp[i % 3]);
  }
  // Gravity feed-forward: the calf pushes (non-zero torque) when standing.
  EXPECT_GT(std::abs(out.command.tau_ff[2]), 1.0);
  EXPECT_EQ(out.command.utime, 1'000'000 + 599 * kTick);
  EXPECT_EQ(out.command.seq, 599);
  ASSERT_EQ(out.command.n_inputs, static_cast<int32_t>(out.command.inputs.size()));
  EXPECT_TRUE(names_input(out.command, channel::kAliengoState, 599));
  EXPECT_TRUE(out.events.empty());
}

TEST_F(StepTest, CommandsStayWithinTheRobotsLimits) {
  // zimp-sim, like the Unitree low level, refuses a feed-forward far beyond the torque limit and
  // keeps the previous command: a stance spike must be clamped, never sent.
  p.arm_load.mass = 400.0;  // a weight no leg can carry
  p.stand.ramp_s = 0.0;
  if (p.wrench_source == WrenchSource::None) p.wrench_source = WrenchSource::StaticArm;
  const ControllerOutputs out = tick(next());
  bool saturated = false;
  for (int i = 0; i < 12; ++i) {
    const double limit = p.robot.torque_limit[i % 3];
    EXPECT_LE(std::abs(out.command.tau_ff[i]), limit) << "joint " << i;
    saturated = saturated || std::abs(out.command.tau_ff[i]) == limit;
    EXPECT_GE(out.command.q_des[i], p.robot.joint_lower[i % 3]);
    EXPECT_LE(out.command.q_des[i], p.robot.joint_upper[i % 3]);
  }
  EXPECT_TRUE(saturated);
}

TEST_F(StepTest, NanStateGoesToDampingWithinOneTickAndSaysWhy) {
  tick(next());
  aliengo_state_t s = next();
  s.q[4] = std::nan("");
  const ControllerOutputs out = tick(s);
  expect_damping(out);
  EXPECT_TRUE(has_event(out, "safe_mode", "non_finite_state"));
  EXPECT_TRUE(has_event(out, "safe_mode", "ALIENGO_STATE.q"));
  // Damping latches, and the event is said once.
  const ControllerOutputs later = tick(next());
  expect_damping(later);
  EXPECT_TRUE(later.events.empty());
}

TEST_F(StepTest, NonUnitQuaternionGoesToDamping) {
  aliengo_state_t s = next();
  s.base_orientation[0] = 0.9;
  const ControllerOutputs out = tick(s);
  expect_damping(out);
  EXPECT_TRUE(has_event(out, "safe_mode", "bad_quaternion"));
}

TEST_F(StepTest, StaleStateGoesToDamping) {
  tick(next());
  aliengo_state_t s = next();
  s.utime += 100'000;  // 0.1 s gap, limit 0.02 s
  const ControllerOutputs out = tick(s);
  expect_damping(out);
  EXPECT_TRUE(has_event(out, "safe_mode", "stale_state"));
}

TEST_F(StepTest, OutOfOrderStateGoesToDamping) {
  const aliengo_state_t first = next();
  const aliengo_state_t second = next();
  tick(second);
  const ControllerOutputs out = tick(first);
  expect_damping(out);
  EXPECT_TRUE(has_event(out, "safe_mode", "out_of_order_state"));
  EXPECT_TRUE(names_input(out.command, channel::kAliengoState, first.seq));
}

TEST_F(StepTest, FallGoesToDamping) {
  tick(next());
  aliengo_state_t s = next();
  s.base_position[2] = 0.08;
  const ControllerOutputs out = tick(s);
  expect_damping(out);
  EXPECT_TRUE(has_event(out, "safe_mode", "fall"));
}

// The robot config's fall limit is on the tilt of the base z axis (the plant's and the checks'
// definition): 30 degrees of roll and 30 of pitch tilt it 41.4 degrees, beyond aliengo.yaml's 40.
TEST_F(StepTest, FallIsTheRobotConfigsTiltOfTheBase) {
  auto tilted = [&](double roll_deg, double pitch_deg) {
    aliengo_state_t s = next();
    const Quat q = Eigen::AngleAxisd(pitch_deg * M_PI / 180, Vec3::UnitY()) * Eigen::AngleAxisd(roll_deg * M_PI / 180, Vec3::UnitX());
    s.base_orientation[0] = q.w();
    s.base_orientation[1] = q.x();
    s.base_orientation[2] = q.y();
    s.base_orientation[3] = q.z();
    s.base_position[2] = 1.0;  // high enough: only the tilt can be a fall
    return s;
  };
  ASSERT_NEAR(p.robot.fall.max_tilt_rad, 40 * M_PI / 180, 1e-12);
  tick(next());
  EXPECT_FALSE(has_event(tick(tilted(35, 0)), "safe_mode", "fall"));
  const ControllerOutputs out = tick(tilted(30, 30));
  expect_damping(out);
  EXPECT_TRUE(has_event(out, "safe_mode", "fall: tilt 0.72"));
}

TEST_F(StepTest, TeleopStartLeavesDampingForStand) {
  aliengo_state_t bad = next();
  bad.dq[0] = INFINITY;
  tick(bad);
  teleop_t t{};
  t.seq = 3;
  t.command = teleop_t::COMMAND_START;
  ControllerInputs in;
  in.teleop = &t;
  const ControllerOutputs out = tick(next(), in);
  EXPECT_TRUE(has_event(out, "safe_mode_cleared"));
  EXPECT_EQ(out.command.mode, int8_t{aliengo_command_t::MODE_STAND});
  EXPECT_TRUE(names_input(out.command, channel::kTeleop, 3));
}

TEST_F(StepTest, SolverFailureHoldsThenGoesToDamping) {
  FailingSolver failing;
  ControllerInputs in;
  in.teleop = &start;
  std::vector<ControllerOutputs> outs;
  for (int k = 0; k < 25 * (p.safety.max_solver_failures + 2); ++k) {
    aliengo_state_t s = next();
    in.state = &s;
    outs.push_back(step(p, state, in, failing));
  }
  ASSERT_TRUE(outs[0].plan.has_value());
  EXPECT_EQ(outs[0].plan->solver_status, int8_t{plan_t::STATUS_FAILED});
  EXPECT_EQ(outs[0].command.mode, int8_t{aliengo_command_t::MODE_HOLD});
  EXPECT_TRUE(has_event(outs[0], "solver_failure", "test failure"));
  EXPECT_TRUE(command_is_finite(outs[0].command));
  expect_ends_damped_by(outs, "solver_failure");
}

TEST_F(StepTest, LateSolvesHoldThenGoToDamping) {
  // The shell gives each solve's measured time to the next tick; over the deadline it is late.
  p.safety.solve_deadline_s = 0.02;
  ControllerInputs in;
  in.teleop = &start;
  auto run = [&](double solve_time_s, int ticks) {
    std::vector<ControllerOutputs> outs;
    std::optional<double> last;
    for (int k = 0; k < ticks; ++k) {
      aliengo_state_t s = next();
      in.state = &s;
      in.last_solve_time_s = last;
      outs.push_back(step(p, state, in, solver));
      last = outs.back().solved ? std::optional<double>(solve_time_s) : std::nullopt;
    }
    return outs;
  };
  const auto fast = run(0.015, 100);
  for (const auto& o : fast) EXPECT_FALSE(has_event(o, "late_solve"));
  EXPECT_EQ(fast.back().command.mode, int8_t{aliengo_command_t::MODE_WALK});

  const auto slow = run(0.040, p.mpc.update_every * (p.safety.max_solver_failures + 3));
  ASSERT_TRUE(has_event(slow[1], "late_solve", "0.040000 s against a deadline of 0.020000 s"));
  EXPECT_EQ(slow[1].command.mode, int8_t{aliengo_command_t::MODE_HOLD});
  expect_ends_damped_by(slow, "late_solve");
}

// swing.gravity_feedforward: a swinging leg's feed-forward is minus the gravity torque of its own
// links at the measured joints; off, a swing leg has none (the inertia's part off for this test).
TEST_F(StepTest, SwingLegsCarryTheirOwnWeightWithTheGravityFeedforward) {
  p.swing.inertia_feedforward = false;
  for (const bool on : {false, true}) {
    p.swing.gravity_feedforward = on;
    const ControllerOutputs out = walk_into_first_swing();
    ASSERT_EQ(out.command.mode, int8_t{aliengo_command_t::MODE_WALK}) << on;
    const aliengo_state_t s = test::standing_state(p.robot, seq - 1, 0);
    Vec3 q;
    for (int j = 0; j < 3; ++j) q[j] = s.q[3 * 1 + j];
    const Vec3 weight = leg_gravity_torque(p.robot, Leg::FL, q, Vec3(0, 0, -kGravity));
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(out.command.tau_ff[3 * 1 + j], on ? -weight[j] : 0.0, 1e-9) << on << " joint " << j;
    EXPECT_GT(weight.norm(), 0.5);
  }
}

// swing.inertia_feedforward: 0.1 s into the first swing (front left, accelerating up and
// forward) its feed-forward gains M qdd + C qd on top of the weight's part; the stance legs'
// commands do not change.
TEST_F(StepTest, SwingLegsGetTheirInertiaWithTheInertiaFeedforward) {
  std::array<aliengo_command_t, 2> command_by_setting{};  // inertia's part off, on
  for (const bool on : {false, true}) {
    p.swing.inertia_feedforward = on;
    const ControllerOutputs out = walk_into_first_swing();
    ASSERT_EQ(out.command.mode, int8_t{aliengo_command_t::MODE_WALK}) << on;
    command_by_setting[on ? 1 : 0] = out.command;
  }
  double swing_change = 0.0, stance_change = 0.0;
  for (int j = 0; j < 12; ++j) {
    const double d = std::abs(command_by_setting[1].tau_ff[j] - command_by_setting[0].tau_ff[j]);
    (j / 3 == static_cast<int>(Leg::FL) ? swing_change : stance_change) += d;
  }
  EXPECT_GT(swing_change, 0.05);  // N m: a crawl's swing accelerates the leg by metres per second squared
  EXPECT_LT(swing_change, 5.0);
  EXPECT_EQ(stance_change, 0.0);
}

// stance.damping_compensation: a stance leg's feed-forward gains the robot's joint damping times
// its measured joint velocity (the actuators' own damping would take that torque out of the forces
// the plan asks for); the swing leg's and every gain stay as they were.
TEST_F(StepTest, StanceLegsMakeUpForTheActuatorsOwnDamping) {
  std::array<aliengo_command_t, 2> command_by_setting{};  // off, on
  aliengo_state_t moving{};
  for (const bool on : {false, true}) {
    p.stance.damping_compensation = on;
    walk_into_first_swing();
    moving = next();
    for (int i = 0; i < 12; ++i) moving.dq[i] = 0.1 * (i + 1);
    const ControllerOutputs out = tick(moving);
    ASSERT_EQ(out.command.mode, int8_t{aliengo_command_t::MODE_WALK}) << on;
    command_by_setting[on ? 1 : 0] = out.command;
  }
  ASSERT_GT(p.robot.joint_damping.minCoeff(), 0.0);
  for (int i = 0; i < 12; ++i) {
    const bool swing = i / 3 == static_cast<int>(Leg::FL);
    const double expected = swing ? 0.0 : p.robot.joint_damping[i % 3] * moving.dq[i];
    EXPECT_NEAR(command_by_setting[1].tau_ff[i] - command_by_setting[0].tau_ff[i], expected, 1e-9) << "joint " << i;
    EXPECT_EQ(command_by_setting[1].kd[i], command_by_setting[0].kd[i]) << "joint " << i;
  }
}

// The first node carries forces only on feet that are down now: in the last 25 ms of the front
// left foot's swing the schedule has it down by the first node's middle, but while it reports no
// contact every plan's first node gives it none (its forces are applied from the tick on).
TEST_F(StepTest, AFootStillSwingingCarriesNothingInTheFirstNode) {
  state = ControllerState{};
  seq = 0;
  ControllerInputs in;
  in.teleop = &start;
  tick(next(), in);
  const double swing_s = (1.0 - p.gait.duty_factor) / p.gait.step_frequency_hz;
  const int touchdown_tick = static_cast<int>((p.walk.start_delay_s + swing_s) * 500);
  const int fl = static_cast<int>(Leg::FL);
  int late_plans = 0;
  for (int k = 1; k < touchdown_tick - 1; ++k) {
    aliengo_state_t s = next();
    const bool swinging = k > static_cast<int>(p.walk.start_delay_s * 500) + 1;
    if (swinging) s.foot_contact[fl] = 0;
    const ControllerOutputs out = tick(s);
    if (!swinging || !out.plan) continue;
    ASSERT_EQ(out.plan->contact[0][static_cast<std::size_t>(fl)], 0) << "tick " << k;
    EXPECT_EQ(out.plan->grf[0][3 * static_cast<std::size_t>(fl) + 2], 0.0) << "tick " << k;
    if (k > touchdown_tick - 13) ++late_plans;  // the first node's middle past the touchdown
  }
  EXPECT_GE(late_plans, 1);  // the case was met
}

TEST_F(StepTest, WalkingStartsTheMpcAndNamesPlan) {
  teleop_t t{};
  t.seq = 1;
  t.command = teleop_t::COMMAND_START;
  t.base_velocity[0] = 0.1;
  ControllerInputs in;
  in.teleop = &t;
  aliengo_state_t s = next();
  const ControllerOutputs out = tick(s, in);
  EXPECT_TRUE(has_event(out, "walk_start"));
  ASSERT_TRUE(out.plan.has_value());
  EXPECT_EQ(out.plan->solver_status, int8_t{plan_t::STATUS_OK});
  EXPECT_EQ(out.plan->n_nodes, p.mpc.horizon);
  EXPECT_TRUE(out.solved);
  EXPECT_EQ(out.command.mode, int8_t{aliengo_command_t::MODE_WALK});
  EXPECT_TRUE(names_input(out.command, channel::kPlan, out.plan->seq));
  for (const input_ref_t& r : out.command.inputs) EXPECT_NE(r.channel, channel::kSimTruth);
  // The plan carries the robot's weight plus the arm's: over the horizon the vertical forces
  // average to it (node 0 lifts the base the 1.3 cm from the standing pose to the reference height).
  double fz = 0;
  for (int k = 0; k < out.plan->n_nodes; ++k) {
    for (int i = 0; i < 4; ++i) fz += out.plan->grf[static_cast<std::size_t>(k)][3 * i + 2] / out.plan->n_nodes;
  }
  ASSERT_EQ(p.wrench_source, WrenchSource::StaticArm);
  EXPECT_NEAR(fz, (p.mpc.mass + p.arm_load.mass) * kGravity, 10.0);
  // The next 24 ticks reuse the plan; the 25th solves again.
  for (int k = 1; k < p.mpc.update_every; ++k) {
    s = next();
    EXPECT_FALSE(tick(s, in).plan.has_value()) << k;
  }
  s = next();
  EXPECT_TRUE(tick(s, in).plan.has_value());
}

TEST_F(StepTest, StaleAuxiliaryInputIsNotUsed) {
  teleop_t t{};
  t.seq = 1;
  t.command = teleop_t::COMMAND_START;
  p.wrench_source = WrenchSource::Observer;
  wrench_t w{};
  w.seq = 5;
  w.utime = 0;  // a second older than the state
  ControllerInputs in;
  in.teleop = &t;
  in.wrench = &w;
  const ControllerOutputs out = tick(next(), in);
  EXPECT_FALSE(names_input(out.command, channel::kWrench, 5));
}

// The heading-frame velocity trim: integral of commanded minus measured, clipped, reset at zero.
TEST(VelocityTrim, IntegratesTheErrorInTheHeadingFrameClipsAndResetsAtZero) {
  WalkParams w;
  w.velocity_trim_gain = 1.0;
  w.velocity_trim_limit = 0.15;
  SrbdState x;
  x.rpy.z() = M_PI / 2;                  // heading along world y
  x.velocity = Vec3(0.0, 0.08, 0.0);     // 0.08 m/s forward in the heading frame
  const Vec3 target(0.1, 0.0, 0.0);
  Vec2 trim = velocity_trim(w, target, target, Vec2::Zero(), x, 0.5);
  EXPECT_NEAR(trim.x(), 0.5 * 0.02, 1e-12);  // 0.02 m/s short for 0.5 s
  EXPECT_NEAR(trim.y(), 0.0, 1e-12);
  for (int k = 0; k < 100; ++k) trim = velocity_trim(w, target, target, trim, x, 0.5);
  EXPECT_NEAR(trim.x(), 0.15, 1e-12);  // clipped
  x.velocity = Vec3(-0.3, 0.1, 0.0);  // world: 0.1 forward and 0.3 to the left in the heading frame
  const Vec2 side = velocity_trim(w, target, target, Vec2::Zero(), x, 0.1);
  EXPECT_NEAR(side.x(), 0.1 * (0.1 - 0.1), 1e-12);
  EXPECT_NEAR(side.y(), 0.1 * -0.3, 1e-12);  // drifting left: the trim asks to the right
  EXPECT_EQ(velocity_trim(w, Vec3::Zero(), target, trim, x, 0.5), Vec2::Zero());  // zero command: reset
}

}  // namespace
}  // namespace zimp::controller
