#pragma once
// Immutable parameters of the controller (the "model" in the params/state/step split). Filled
// from YAML by parse_controller_config; every field is documented in controller/README.md.
// No field has a value of its own here (all zero): the values are the YAML's
// (datasets/configs/controller.yaml), so a number in this header cannot disagree with the file run.

#include <optional>
#include <string>

#include "zimp/core/params.hpp"

namespace zimp::controller {

// Joint-space PD gains, the same on every leg (hip, thigh, calf).
struct JointGains {
  Vec3 kp = Vec3::Zero();
  Vec3 kd = Vec3::Zero();
};

struct StandParams {
  JointGains gains;
  double ramp_s{};  // blend from the first measured pose to the standing pose
  bool gravity_feedforward{};  // add -J^T f with the weight split over the stance feet
};

// What sends the controller to damping (DESIGN.md reliability rules). A fall is the robot
// config's (robot.fall, core/fall.hpp), the same for the plant and the checks.
struct SafetyParams {
  double stale_after_s{};  // ALIENGO_STATE utime gap above this: stale
  double aux_stale_after_s{};  // ARM_STATE / ZIMP_WRENCH older than this: not used
  double quaternion_tolerance{};  // | |q| - 1 | above this: bad orientation
  Vec3 damping_kd = Vec3::Zero();  // joint damping in damping mode
  int max_solver_failures{};  // consecutive failed (or late) MPC solves held before damping
  // A solve that took longer than this (measured by the shell, given to the next step as an
  // input and recorded in ZIMP_PLAN.solve_time_s) is late: hold, then damping like a failure.
  // 0: no deadline (lockstep simulation waits for the controller).
  double solve_deadline_s{};
};

// Where the disturbance wrench of the nominal MPC comes from: none; the arm and payload's weight
// at their static pose (the paper's nominal: a fixed external wrench); or that plus the
// end-effector wrench the observer estimates (ZIMP_WRENCH, the ARMPC's input). Never the plant's
// truth, which a robot does not have.
enum class WrenchSource { None, StaticArm, Observer };

// The arm and payload as the nominal MPC knows them: their mass and its centre in the base frame
// at the arm's nominal carrying pose (arm config's nominal_ee), whatever the arm does.
struct StaticArmLoad {
  double mass{};  // kg, arm and payload
  Vec3 com = Vec3::Zero();  // base frame
};

struct WalkParams {
  double autostart_after_s{};  // walk this long after the first state; < 0: wait for ZIMP_TELEOP
  Vec3 velocity = Vec3::Zero();  // forward, lateral (m/s), yaw rate (rad/s), base frame, for autostart
  double max_acceleration{};  // m/s^2 ramp of the commanded velocity (smooth start and stop)
  double start_delay_s{};  // four-leg stance after the start before the first lift-off
  // Heading-frame velocity trim: the integral (gain 1/s) of commanded minus measured horizontal
  // velocity, each axis clipped to +-limit, reset whenever the command is zero.
  double velocity_trim_gain{};
  double velocity_trim_limit{};
};

// Footholds kept off the terrain map's edges (foothold_edges.hpp): swing.foothold_edges.
struct FootholdEdgeParams {
  double clearance{};  // m from the foot's centre to any edge (0: footholds go where Raibert puts them)
  double step{};       // m: neighbouring columns this far apart in height meet at an edge
  double search{};     // m: how far from the Raibert foothold a clear one is looked for
};

struct SwingParams {
  JointGains gains;
  double foothold_velocity_gain{};  // Raibert term k (v - v_des), s
  double foothold_lateral_offset{};  // m, outward from the hip, widens the support polygon
  double foothold_zmp_shift{};  // 0..1: share of the static ZMP offset the footholds move by
  double touchdown_depth{};  // m below the ground at the end of swing, for a firm contact
  double max_reach{};  // m: a foothold stays this close (xy) to its hip at touchdown
  // Touchdown as the feet report it (ALIENGO_STATE.foot_contact), not only as the gait schedules
  // it (walk_contacts.hpp):
  double early_touchdown_phase{};  // 0..1: a swing foot down past this phase is in stance from then on (1: never)
  double late_touchdown_max_s{};   // s: a foot not down when its swing ends reaches down this long at most (0: never)
  double late_reach_speed{};       // m/s: how fast it reaches down meanwhile
  FootholdEdgeParams edges;
  bool gravity_feedforward = false;  // swing legs: tau_ff cancels the leg's own weight (leg_gravity_torque)
  bool inertia_feedforward = false;  // swing legs: tau_ff adds M qdd + C qd along the swing's path (leg_inertial_torque)
};

struct StanceParams {
  JointGains gains;  // on top of the -J^T f feed-forward
  // tau_ff adds the robot's joint damping times the measured joint velocity: the actuators' own
  // damping (robot.joint_damping) would otherwise take its torque out of the forces -J^T f asks for.
  bool damping_compensation = false;
};

// Which MpcSolver solves the MPC: the structured interior point (structured_solver.hpp) or
// Ipopt, the reference it is checked against.
enum class MpcSolverKind { Structured, Ipopt };
const char* to_string(MpcSolverKind k);

// What the MPC predicts (mpc.model): the single rigid body with the arm as a fixed wrench (the
// paper's nominal, srbd_mpc.hpp), or with the arm's joints and spring-dampers in its state (the
// ARMPC, armpc_model.hpp).
enum class MpcModel { Srbd, Armpc };
const char* to_string(MpcModel m);

// The single-rigid-body model and the nominal MPC (paper's PACC baseline).
struct MpcParams {
  MpcModel model{};  // srbd or armpc (mpc.model; srbd when absent)
  MpcSolverKind solver{};  // structured or ipopt (mpc.solver)
  double dt{};  // s between horizon nodes
  int horizon{};  // nodes
  int update_every{};  // ALIENGO_STATE ticks between solves (lockstep)
  // 0: a plan is solved and applied in the tick that asks for it. d > 0: the solve runs beside
  // the ticks (the node's own thread) and its plan is applied d ticks later, whatever the clock
  // says (the tick waits for it there): the same bits live, in lockstep and in replay.
  int apply_after_ticks{};
  double mass{};  // kg, the robot without the arm (arm and payload: disturbance wrench)
  Vec3 inertia = Vec3::Zero();  // body-frame inertia of trunk + legs lumped, kg m^2 (`model`: rigid_body_from_model)
  Vec3 com_offset = Vec3::Zero();  // CoM in the base frame, m (`model`: rigid_body_from_model)
  double mu{};  // friction cone coefficient (the MPC uses the inscribed pyramid)
  double fz_min{};  // N, per stance foot
  double fz_max{};
  double zmp_margin{};  // m (paper): the margin the sway aims past and the checks test
  // m the ZMP rows keep beyond zmp_margin: the plan's own back-off, so that execution errors of
  // a few mm do not land half the ticks under the checked margin (the rows' margin is the sum).
  double zmp_backoff{};
  // m: the rows' margin instead, when the gait has two-leg phases (has_two_leg_phases, set from
  // the gait as the config is read): in every support of such a gait, the four-foot start and
  // stop included. Between two of them every three-foot support starts with
  // the CoM on a two-leg segment's line and has to carry it across to the next one: that takes a
  // CoP outside the CoM, which a CoP held 0.05 m inside the support cannot give (controller/
  // README.md "Duty 0.7").
  // Absent (configs from before it, as old logs recorded them): zmp_margin + zmp_backoff.
  std::optional<double> zmp_row_margin_two_leg;
  bool two_leg_phases = false;
  double base_height{};  // m above the ground, reference
  // Diagonal weights on (rpy, position, angular velocity, linear velocity) errors and on forces.
  Vec3 w_rpy = Vec3::Zero(), w_pos = Vec3::Zero(), w_omega = Vec3::Zero(), w_vel = Vec3::Zero();
  double w_force{};
  double slack_linear{};  // cost per metre of ZMP slack per node
  double slack_quadratic{};
  double max_position_lead{};  // m: the position reference never runs further ahead than this
  double max_yaw_lead{};  // rad: nor the yaw reference further from the measured yaw
  double sway_gain{};  // 0..1: how far the position reference moves the static ZMP into the support
  double sway_time_constant_s{};  // s: lag of the sway reference along the horizon
  double sway_lead_s{};  // s: the sway aims into the feet that stay down this long
  // s: the same while turning in place (a yaw rate and no horizontal velocity commanded): without
  // forward motion to carry it, the body needs the longer lead to cross between diagonal supports.
  double sway_lead_turn_s{};
  double max_sway_onto_segment{};  // m: aim at a two-foot segment's middle only if the static ZMP is this close
  double sway_centering{};  // 0..1: how far the static ZMP is aimed from where it is toward the support's centroid
  double sway_extra_inset{};  // m: the sway aims the static ZMP this much deeper inside the support than zmp_margin
};

// The arm as the ARMPC predicts it: static_arm's arm model and payload, the springs and dampers of
// armpc.regime (preloaded so that the arm's nominal pose is the equilibrium with this payload),
// and the weights on the joints' deviation from that rest pose and on their rates.
struct ArmpcParams {
  ArmParams arm;
  double payload_kg{};
  ArmJointSprings springs;
  Vec3 rest_pose = Vec3::Zero();
  Vec3 w_joint = Vec3::Zero(), w_joint_rate = Vec3::Zero();
  // While an end-effector target is asked for: its cost (m^-2 per world axis), how far along the
  // horizon it is moved on at its velocity, and the base's position and rpy weights meanwhile.
  Vec3 w_ee = Vec3::Zero();
  double ee_lookahead_s = 0;
  Vec3 ee_w_base_position = Vec3::Zero(), ee_w_base_rpy = Vec3::Zero();
};

struct ControllerParams {
  RobotParams robot;
  GaitParams gait;
  StandParams stand;
  SafetyParams safety;
  WalkParams walk;
  SwingParams swing;
  StanceParams stance;
  MpcParams mpc;
  WrenchSource wrench_source{};
  StaticArmLoad arm_load;  // static_arm.arm_config at its nominal pose with static_arm.payload
  ArmpcParams armpc;       // mpc.model armpc only
};

// The controller section of a YAML file (key `controller`); robot and gait come from their own
// files (core/config.hpp). payload_kg >= 0 and a non-empty regime replace static_arm.payload and
// armpc.regime (what a scenario or the operator says is on the arm). Throws zimp::ConfigError
// naming the field.
ControllerParams parse_controller_config(const std::string& yaml_text, const std::string& source,
                                         const RobotParams& robot, const GaitParams& gait, const ArmParams& arm,
                                         double payload_kg = -1.0, const std::string& regime = "");

// File names a controller config refers to (relative to its folder), before they are loaded.
struct ControllerConfigFiles {
  std::string robot_config;
  std::string gait_config;
  std::string arm_config;  // static_arm.arm_config
};

// Trunk and legs as one rigid body in the standing pose (robot.standing.joints): mass, CoM in the
// base frame, and the diagonal of the inertia about that CoM in base axes (its off-diagonal terms,
// under 2 % of the diagonal for the Aliengo, are left out as the SRBD's diagonal inertia does).
struct RigidBodyModel {
  double mass{};
  Vec3 com = Vec3::Zero();
  Vec3 inertia = Vec3::Zero();
};
RigidBodyModel rigid_body_from_model(const RobotParams& robot);

// The arm's mass with the payload and its centre at the nominal carrying pose (base frame).
// Throws std::invalid_argument when the nominal pose is out of the arm's reach.
StaticArmLoad static_arm_load(const ArmParams& arm, double payload_kg);
ControllerConfigFiles parse_controller_config_files(const std::string& yaml_text, const std::string& source);

const char* to_string(WrenchSource s);

}  // namespace zimp::controller
