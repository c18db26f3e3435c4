#include "zimp/controller/controller_params.hpp"

#include <cmath>
#include <stdexcept>

#include "zimp/controller/gait.hpp"
#include "zimp/core/arm_model.hpp"
#include "zimp/core/arm_modes.hpp"
#include "zimp/core/config.hpp"
#include "zimp/core/whole_body.hpp"

namespace zimp::controller {
namespace {

JointGains parse_gains(const ConfigReader& r) { return {r.non_negative_vec3("kp"), r.non_negative_vec3("kd")}; }

int positive_int(const ConfigReader& r, const std::string& key) {
  const double v = r.positive(key);
  if (v != std::floor(v) || v > 1e6) r.fail(key, "must be a positive integer");
  return static_cast<int>(v);
}

WrenchSource parse_wrench_source(const ConfigReader& r, const std::string& key) {
  const std::string s = r.text(key);
  for (WrenchSource w : {WrenchSource::None, WrenchSource::StaticArm, WrenchSource::Observer}) {
    if (s == to_string(w)) return w;
  }
  r.fail(key, "unknown source '" + s + "' (expected none, static_arm or observer)");
}

MpcModel parse_model(const ConfigReader& r, const std::string& key) {
  if (!r.has(key)) return MpcModel::Srbd;
  const std::string s = r.text(key);
  for (MpcModel m : {MpcModel::Srbd, MpcModel::Armpc}) {
    if (s == to_string(m)) return m;
  }
  r.fail(key, "unknown model '" + s + "' (expected srbd or armpc)");
}

MpcSolverKind parse_solver(const ConfigReader& r, const std::string& key) {
  const std::string s = r.text(key);
  for (MpcSolverKind k : {MpcSolverKind::Structured, MpcSolverKind::Ipopt}) {
    if (s == to_string(k)) return k;
  }
  r.fail(key, "unknown solver '" + s + "' (expected structured or ipopt)");
}

// A vector, or the word `model` for the value the robot model gives.
Vec3 vec3_or_model(const ConfigReader& r, const std::string& key, const Vec3& model) {
  if (r.has(key)) {
    try {
      if (r.text(key) == "model") return model;
    } catch (const ConfigError&) {  // not text: a vector
      return r.vec3(key);
    }
  }
  return r.vec3(key);  // missing, or other text: the reader's error
}

}  // namespace

RigidBodyModel rigid_body_from_model(const RobotParams& robot) {
  struct Part {
    double mass;
    Vec3 com;
    Mat3 inertia;  // about its own CoM, base axes
  };
  std::vector<Part> parts{{robot.trunk.mass, robot.trunk.com, Mat3(robot.trunk.inertia.asDiagonal())}};
  for (int i = 0; i < kNumLegs; ++i) {
    const Leg leg = static_cast<Leg>(i);
    for (LegLink link : {LegLink::Hip, LegLink::Thigh, LegLink::Calf}) {
      const RigidLink l = mirrored_leg_link(robot, leg, link);
      const Frame f = leg_link_frame(robot, leg, link, robot.standing_joints);
      parts.push_back({l.mass, f.origin + f.rotation * l.com, f.rotation * l.inertia.asDiagonal() * f.rotation.transpose()});
    }
  }
  RigidBodyModel m;
  for (const Part& p : parts) {
    m.mass += p.mass;
    m.com += p.mass * p.com;
  }
  m.com /= m.mass;
  Mat3 inertia = Mat3::Zero();
  for (const Part& p : parts) {
    const Vec3 r = p.com - m.com;
    inertia += p.inertia + p.mass * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
  }
  m.inertia = inertia.diagonal();
  return m;
}

const char* to_string(MpcSolverKind k) {
  switch (k) {
    case MpcSolverKind::Structured: return "structured";
    case MpcSolverKind::Ipopt: return "ipopt";
  }
  return "?";
}

const char* to_string(MpcModel m) {
  switch (m) {
    case MpcModel::Srbd: return "srbd";
    case MpcModel::Armpc: return "armpc";
  }
  return "?";
}

const char* to_string(WrenchSource s) {
  switch (s) {
    case WrenchSource::None: return "none";
    case WrenchSource::StaticArm: return "static_arm";
    case WrenchSource::Observer: return "observer";
  }
  return "?";
}

ControllerConfigFiles parse_controller_config_files(const std::string& yaml_text, const std::string& source) {
  const ConfigReader r = ConfigReader(yaml_text, source).child("controller");
  return {r.text("robot_config"), r.text("gait_config"), r.child("static_arm").text("arm_config")};
}

StaticArmLoad static_arm_load(const ArmParams& arm, double payload_kg) {
  const std::optional<Vec3> q = arm_nominal_configuration(arm);
  if (!q) throw std::invalid_argument("the arm's nominal_ee is out of its reach");
  const MassPoint m = arm_com_base(arm, payload_kg, *q);
  return {m.mass, m.com};
}

ControllerParams parse_controller_config(const std::string& yaml_text, const std::string& source, const RobotParams& robot,
                                         const GaitParams& gait, const ArmParams& arm, double payload_kg,
                                         const std::string& regime) {
  const ConfigReader doc(yaml_text, source);
  const ConfigReader r = doc.child("controller");
  r.allow("robot_config");  // the files, read by parse_controller_config_files
  r.allow("gait_config");
  ControllerParams p;
  p.robot = robot;
  p.gait = gait;

  const ConfigReader stand = r.child("stand");
  p.stand.gains = parse_gains(stand);
  p.stand.ramp_s = stand.non_negative("ramp_s");
  p.stand.gravity_feedforward = stand.flag_or("gravity_feedforward", true);

  const ConfigReader safety = r.child("safety");
  p.safety.stale_after_s = safety.positive("stale_after_s");
  p.safety.aux_stale_after_s = safety.positive("aux_stale_after_s");
  p.safety.quaternion_tolerance = safety.positive("quaternion_tolerance");
  p.safety.damping_kd = safety.non_negative_vec3("damping_kd");
  p.safety.max_solver_failures = positive_int(safety, "max_solver_failures");
  p.safety.solve_deadline_s = safety.has("solve_deadline_s") ? safety.non_negative("solve_deadline_s") : 0.0;

  const ConfigReader walk = r.child("walk");
  p.walk.autostart_after_s = walk.number("autostart_after_s");
  p.walk.velocity = walk.vec3("velocity");
  p.walk.max_acceleration = walk.positive("max_acceleration");
  p.walk.start_delay_s = walk.non_negative("start_delay_s");
  p.walk.velocity_trim_gain = walk.non_negative("velocity_trim_gain");
  p.walk.velocity_trim_limit = walk.non_negative("velocity_trim_limit");

  const ConfigReader swing = r.child("swing");
  p.swing.gains = parse_gains(swing);
  p.swing.foothold_velocity_gain = swing.non_negative("foothold_velocity_gain");
  p.swing.foothold_lateral_offset = swing.number("foothold_lateral_offset");
  p.swing.touchdown_depth = swing.non_negative("touchdown_depth");
  p.swing.foothold_zmp_shift = swing.non_negative("foothold_zmp_shift");
  if (p.swing.foothold_zmp_shift > 1.0) swing.fail("foothold_zmp_shift", "must be within [0, 1]");
  p.swing.max_reach = swing.positive("max_reach");
  p.swing.early_touchdown_phase = swing.non_negative("early_touchdown_phase");
  if (p.swing.early_touchdown_phase > 1.0) swing.fail("early_touchdown_phase", "must be within [0, 1]");
  p.swing.late_touchdown_max_s = swing.non_negative("late_touchdown_max_s");
  p.swing.late_reach_speed = swing.non_negative("late_reach_speed");
  p.swing.gravity_feedforward = swing.flag_or("gravity_feedforward", false);
  p.swing.inertia_feedforward = swing.flag_or("inertia_feedforward", false);
  if (swing.has("foothold_edges")) {
    const ConfigReader edges = swing.child("foothold_edges");
    p.swing.edges.clearance = edges.non_negative("clearance");
    p.swing.edges.step = edges.positive("step");
    p.swing.edges.search = edges.non_negative("search");
  }

  const ConfigReader stance = r.child("stance");
  p.stance.gains = parse_gains(stance);
  p.stance.damping_compensation = stance.flag_or("damping_compensation", false);

  const ConfigReader mpc = r.child("mpc");
  p.mpc.model = parse_model(mpc, "model");
  p.mpc.solver = parse_solver(mpc, "solver");
  p.mpc.dt = mpc.positive("dt");
  p.mpc.horizon = positive_int(mpc, "horizon");
  p.mpc.update_every = positive_int(mpc, "update_every");
  const double after = mpc.number_or("apply_after_ticks", 0.0);
  if (after != std::floor(after) || after < 0 || after >= p.mpc.update_every) {
    mpc.fail("apply_after_ticks", "must be an integer from 0 to update_every - 1");
  }
  p.mpc.apply_after_ticks = static_cast<int>(after);
  p.mpc.mass = mpc.positive("mass");
  const RigidBodyModel body = rigid_body_from_model(robot);
  p.mpc.inertia = vec3_or_model(mpc, "inertia", body.inertia);
  if (!(p.mpc.inertia.array() > 0).all()) mpc.fail("inertia", "must be positive (or model)");
  p.mpc.com_offset = vec3_or_model(mpc, "com_offset", body.com);
  p.mpc.mu = mpc.positive("mu");
  p.mpc.fz_min = mpc.non_negative("fz_min");
  p.mpc.fz_max = mpc.positive("fz_max");
  if (!(p.mpc.fz_max > p.mpc.fz_min)) mpc.fail("fz_max", "must be above fz_min");
  p.mpc.zmp_margin = mpc.non_negative("zmp_margin");
  p.mpc.zmp_backoff = mpc.non_negative("zmp_backoff");
  if (mpc.has("zmp_row_margin_two_leg")) p.mpc.zmp_row_margin_two_leg = mpc.non_negative("zmp_row_margin_two_leg");
  p.mpc.two_leg_phases = has_two_leg_phases(gait);
  p.mpc.base_height = mpc.positive("base_height");
  const ConfigReader w = mpc.child("weights");
  p.mpc.w_rpy = w.non_negative_vec3("rpy");
  p.mpc.w_pos = w.non_negative_vec3("position");
  p.mpc.w_omega = w.non_negative_vec3("angular_velocity");
  p.mpc.w_vel = w.non_negative_vec3("linear_velocity");
  p.mpc.w_force = w.positive("force");
  p.mpc.slack_linear = w.non_negative("slack_linear");
  p.mpc.slack_quadratic = w.positive("slack_quadratic");
  p.mpc.max_position_lead = mpc.positive("max_position_lead");
  p.mpc.max_yaw_lead = mpc.positive("max_yaw_lead");
  p.mpc.sway_gain = mpc.non_negative("sway_gain");
  if (p.mpc.sway_gain > 1.0) mpc.fail("sway_gain", "must be within [0, 1]");
  p.mpc.sway_lead_s = mpc.non_negative("sway_lead_s");
  p.mpc.sway_lead_turn_s = mpc.non_negative("sway_lead_turn_s");
  p.mpc.max_sway_onto_segment = mpc.non_negative("max_sway_onto_segment");
  p.mpc.sway_centering = mpc.non_negative("sway_centering");
  if (p.mpc.sway_centering > 1.0) mpc.fail("sway_centering", "must be within [0, 1]");
  p.mpc.sway_time_constant_s = mpc.non_negative("sway_time_constant_s");
  p.mpc.sway_extra_inset = mpc.non_negative("sway_extra_inset");

  p.wrench_source = parse_wrench_source(r, "wrench_source");
  const ConfigReader static_arm = r.child("static_arm");
  static_arm.allow("arm_config");  // the file, read by parse_controller_config_files
  const double payload = payload_kg >= 0 ? payload_kg : static_arm.non_negative("payload");
  if (payload_kg >= 0) static_arm.allow("payload");
  try {
    p.arm_load = static_arm_load(arm, payload);
  } catch (const std::invalid_argument& e) {
    static_arm.fail("arm_config", e.what());
  }
  if (p.mpc.model == MpcModel::Armpc) {
    const ConfigReader a = r.child("armpc");
    p.armpc.arm = arm;
    p.armpc.payload_kg = payload;
    const ArmRegime arm_regime = regime.empty() ? parse_regime(a.text("regime"), source, a.path("regime"))
                                                : parse_regime(regime, "command line", "--regime");
    if (!regime.empty()) a.allow("regime");
    try {
      const ArmSetup setup = make_arm_setup(arm, payload, arm_regime);
      p.armpc.springs = setup.springs;
      p.armpc.rest_pose = setup.q_nominal;
    } catch (const std::invalid_argument& e) {
      a.fail("regime", e.what());
    }
    const ConfigReader aw = a.child("weights");
    p.armpc.w_joint = aw.non_negative_vec3("joint_position");
    p.armpc.w_joint_rate = aw.non_negative_vec3("joint_velocity");
    const ConfigReader ae = a.child("end_effector");
    p.armpc.w_ee = ae.non_negative_vec3("weight");
    p.armpc.ee_lookahead_s = ae.non_negative("lookahead_s");
    p.armpc.ee_w_base_position = ae.non_negative_vec3("base_position");
    p.armpc.ee_w_base_rpy = ae.non_negative_vec3("base_rpy");
  } else if (r.has("armpc")) {
    r.fail("armpc", "only with mpc.model armpc");
  }
  doc.reject_unknown_keys();
  return p;
}

}  // namespace zimp::controller
