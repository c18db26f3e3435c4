#include "zimp/checks/session_checker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "zimp/checks/system_model.hpp"
#include "zimp/core/arm_model.hpp"
#include "zimp/core/fall.hpp"
#include "zimp/core/support_polygon.hpp"
#include "zimp/core/zmp.hpp"

namespace zimp::checks {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr std::size_t kHistory = 8;  // recent messages kept for matching to a state tick
constexpr double kPolygonEvery_s = 0.1;

double seconds(int64_t us) { return static_cast<double>(us) * 1e-6; }

template <typename T>
void push_bounded(std::deque<T>& d, T v, std::size_t n = kHistory) {
  d.push_back(std::move(v));
  while (d.size() > n) d.pop_front();
}

// The latest sample at or before `utime` (none if all are later).
template <typename T>
const T* latest_at(const std::deque<T>& d, int64_t utime) {
  const T* best = nullptr;
  for (const T& s : d) {
    if (s.utime <= utime && (!best || s.utime >= best->utime)) best = &s;
  }
  return best;
}

Vec3 v3(const double* a) { return {a[0], a[1], a[2]}; }

// The ground under the stance feet: the fitted plane for 3 or more, else horizontal through
// their mean height (as `zimp analyze zmp` does).
ReferencePlane stance_plane(const std::vector<Vec3>& stance) {
  if (stance.size() >= 3) return fit_reference_plane(stance);
  double z = 0.0;
  for (const Vec3& p : stance) z += p.z();
  return {Vec3(0, 0, z / static_cast<double>(stance.size())), Vec3::UnitZ()};
}

}  // namespace

SessionChecker::SessionChecker(CheckParams params) : p_(std::move(params)) {
  m_.min_margin_m = std::numeric_limits<double>::infinity();
  m_.min_base_height_m = std::numeric_limits<double>::infinity();
}

void SessionChecker::consume(const aliengo_state_t& m) {
  check_integrity(m);
  if (have_pending_) evaluate(pending_);
  pending_ = m;
  have_pending_ = true;
}

void SessionChecker::consume(const arm_state_t& m) {
  arm_q_ = v3(m.q);
  have_arm_ = true;
}

void SessionChecker::consume(const aliengo_command_t& m) {
  for (const input_ref_t& in : m.inputs) {
    if (in.channel != channel::kAliengoState) continue;
    const double age = seconds(m.utime - in.utime);
    m_.max_state_staleness_s = std::max(m_.max_state_staleness_s.value_or(0.0), age);
  }
}

void SessionChecker::consume(const plan_t& m) {
  ++m_.plans;
  const bool late = m.solver_status == plan_t::STATUS_LATE || m.solver_status == plan_t::STATUS_SKIPPED;
  if (late || m.solve_time_s > p_.thresholds.mpc_deadline_s) ++m_.deadline_misses;
  if (m.solver_status == plan_t::STATUS_INFEASIBLE || m.solver_status == plan_t::STATUS_FAILED) ++m_.solver_failures;
  if (m.n_nodes < 1) return;

  PlanSample s;
  s.utime = m.utime;
  for (const input_ref_t& in : m.inputs) {
    if (in.channel == channel::kAliengoState) s.state_utime = in.utime;
  }
  if (p_.record_series && have_first_ && m.dt > 0) {
    const auto k = static_cast<std::size_t>(std::lround(kArmPredictionAhead_s / m.dt));
    if (k < m.arm_state.size()) {
      const Vec3 q(m.arm_state[k][0], m.arm_state[k][1], m.arm_state[k][2]);
      if (!q.isZero()) series_.arm_predictions.push_back({seconds(m.utime - first_utime_) + static_cast<double>(k) * m.dt, q});
    }
  }
  for (int i = 0; i < 12; ++i) s.grf[static_cast<std::size_t>(i)] = m.grf[0][static_cast<std::size_t>(i)];
  for (int leg = 0; leg < kNumLegs; ++leg) s.contact[static_cast<std::size_t>(leg)] = m.contact[0][static_cast<std::size_t>(leg)];
  s.margin = m.margin[0];

  // Friction cone and unilateral contact of the commanded (node 0) forces.
  const double mu = p_.thresholds.friction_mu;
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    const Vec3 f(s.grf[3 * leg], s.grf[3 * leg + 1], s.grf[3 * leg + 2]);
    if (!s.contact[leg]) {
      if (f.norm() > 1e-6) ++m_.unilateral_violations;  // a swing foot cannot push
      continue;
    }
    if (f.z() < -1e-6) {
      ++m_.unilateral_violations;
    } else if (f.head<2>().norm() > mu * f.z() + 1e-6) {
      ++m_.friction_cone_violations;
    }
  }
  push_bounded(plans_, s);
  if (s.state_utime >= 0) push_bounded(plans_to_compare_, s, 64);
}

void SessionChecker::consume(const wrench_t& m) {
  saw_wrench_ = true;
  push_bounded(wrenches_, Timed3{m.utime, v3(m.force), v3(m.point)});
}

void SessionChecker::consume(const sim_truth_t& m) {
  saw_truth_ = true;
  push_bounded(truths_, TruthSample{m.utime, m.total_mass, v3(m.com_position), v3(m.com_acceleration), v3(m.ee_force),
                                    v3(m.ee_position)});
}

void SessionChecker::consume(const teleop_t& m) {
  if (m.ee_reference_active && ee_reference_start_utime_ < 0) ee_reference_start_utime_ = m.utime;
  push_bounded(ee_references_, EeReference{m.utime, m.ee_reference_active != 0, v3(m.ee_reference)});
}

void SessionChecker::consume(const event_t& m) {
  const double t = have_first_ ? seconds(m.utime - first_utime_) : 0.0;
  if (m.kind == "fall") {
    m_.fell = true;
    if (!m_.fall_time_s) m_.fall_time_s = t;
  }
  if (p_.record_series) series_.events.push_back({t, m.kind, m.text});
}

void SessionChecker::check_integrity(const aliengo_state_t& s) {
  if (!have_first_) {
    have_first_ = true;
    first_utime_ = s.utime;
  } else {
    const int64_t dt = s.utime - last_state_utime_;
    if (dt <= 0) {
      ++m_.state_out_of_order;
      return;  // not a new tick; do not let it shorten the next interval
    }
    const double gap = seconds(dt);
    m_.max_state_gap_s = std::max(m_.max_state_gap_s, gap);
    if (gap > p_.thresholds.max_state_gap_s) ++m_.state_gaps;
    if (s.seq > last_state_seq_ + 1) m_.state_seq_dropped += s.seq - last_state_seq_ - 1;
  }
  last_state_utime_ = s.utime;
  last_state_seq_ = s.seq;

  // Joint limits hold over the whole log.
  bool torque_bad = false, position_bad = false;
  for (int i = 0; i < 12; ++i) {
    const auto j = static_cast<std::size_t>(i % 3);
    const double tau = std::abs(s.tau_est[static_cast<std::size_t>(i)]);
    const double q = s.q[static_cast<std::size_t>(i)];
    if (tau > p_.robot.torque_limit[static_cast<Eigen::Index>(j)] * (1.0 + 1e-3)) torque_bad = true;
    if (q < p_.robot.joint_lower[static_cast<Eigen::Index>(j)] - 1e-3 || q > p_.robot.joint_upper[static_cast<Eigen::Index>(j)] + 1e-3) {
      position_bad = true;
    }
  }
  m_.torque_limit_violations += torque_bad;
  m_.position_limit_violations += position_bad;
}

void SessionChecker::evaluate(const aliengo_state_t& s) {
  last_evaluated_utime_ = s.utime;
  const double t = seconds(s.utime - first_utime_);
  const Thresholds& th = p_.thresholds;

  // Feet in the world and the support polygon from the contact flags.
  const BaseState base = base_state(s);
  std::array<Vec3, kNumLegs> feet = foot_contact_points(p_.robot, s);
  const TruthSample* truth = latest_at(truths_, s.utime);
  const bool estimated_base = s.base_source == aliengo_state_t::BASE_FROM_ESTIMATOR;
  if (truth && estimated_base) {
    // A bridge's log in the simulator: the base is the estimator's (its x, y drift from leg
    // odometry) and the ZMP the truth's. The feet move onto the truth's frame by the difference
    // of the true CoM and the estimated state's kinematic one (the orientation is the IMU's).
    const MassPoint estimated = kinematic_system(p_.robot, p_.arm, p_.payload_kg, s, have_arm_ ? arm_q_ : arm_nominal_q(p_.arm));
    const Vec3 shift = truth->com - estimated.com;
    for (Vec3& f : feet) f += shift;
  }
  std::array<bool, kNumLegs> contact{};
  std::vector<Vec3> stance;
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    contact[leg] = s.foot_contact[leg];
    if (contact[leg]) stance.push_back(feet[leg]);
  }

  // The system: robot + arm + payload. Truth when the simulator logged this tick.
  ZmpInput z;
  const Timed3* wrench = latest_at(wrenches_, s.utime);
  if (truth) {
    z.mass = truth->mass;
    z.com = truth->com;
    z.com_acc = truth->com_acc;
    z.external = {truth->force, truth->point};
    m_.zmp_source = estimated_base ? "sim_truth, the estimated base moved onto it by the CoM" : "sim_truth";
    m_.force_source = "sim_truth";
    if (wrench) {
      observer_sq_ += (wrench->a - truth->force).squaredNorm();
      ++observer_ticks_;
    }
  } else {
    const MassPoint sys = kinematic_system(p_.robot, p_.arm, p_.payload_kg, s, have_arm_ ? arm_q_ : arm_nominal_q(p_.arm));
    z.mass = sys.mass;
    z.com = sys.com;
    z.com_acc = base.acceleration_from_imu;
    if (wrench) z.external = {wrench->a, wrench->b};
    m_.zmp_source = "kinematics+imu";
    m_.force_source = wrench ? "observer" : "none";
  }

  double margin = std::numeric_limits<double>::quiet_NaN();
  Vec2 zmp_xy = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  std::vector<Vec2> polygon_xy;
  if (!stance.empty()) {
    const ReferencePlane plane = stance_plane(stance);
    const Vec3 zmp = zmp_general(z, plane.point, plane.normal);
    if (zmp.allFinite()) {
      const SupportPolygon polygon = support_polygon(feet, contact, plane);
      margin = support_polygon_margin(polygon, project_to_plane(plane, zmp));
      zmp_xy = zmp.head<2>();
    }
    double ground = 0.0;
    for (const Vec3& p : stance) ground += p.z();
    ground_z_ = ground / static_cast<double>(stance.size());
    have_ground_ = true;
    if (p_.record_series) {
      // World x-y outline for the figure (the margin itself is taken in the stance plane).
      std::vector<Vec2> pts;
      for (const Vec3& p : stance) pts.push_back(p.head<2>());
      polygon_xy = support_polygon_2d(pts).vertices;
    }
  }
  push_bounded(recent_margins_, {s.utime, margin}, 256);
  resolve_plan_comparisons(false);

  if (t + 1e-9 < th.window_start_s) return;

  // Falls; the stability metrics cover the window up to the first one (what follows is the
  // robot on the ground, not its balance).
  const double height = base.position.z() - (have_ground_ ? ground_z_ : 0.0);
  m_.min_base_height_m = std::min(m_.min_base_height_m, height);
  m_.max_tilt_deg = std::max(m_.max_tilt_deg, base.tilt * kRadToDeg);
  if (has_fallen(p_.robot.fall, height, base.tilt) && !m_.fall_time_s) {
    m_.fell = true;
    m_.fall_time_s = t;
  }
  if (m_.fall_time_s && t >= *m_.fall_time_s) return;

  // End-effector tracking, once the reference has run kEeSettle_s.
  const EeReference* ee_ref = latest_at(ee_references_, s.utime);
  const bool tracking = ee_ref && ee_ref->active;
  const Vec3 ee = !tracking ? Vec3::Zero()
                  : truth   ? truth->point
                            : Vec3(base.pose.position + base.pose.orientation *
                                                           arm_forward_kinematics(p_.arm, have_arm_ ? arm_q_ : arm_nominal_q(p_.arm)).end_effector);
  if (tracking && seconds(s.utime - ee_reference_start_utime_) + 1e-9 >= kEeSettle_s) {
    const Vec3 e = (ee - ee_ref->position).cwiseAbs();
    ee_error_sq_ += e.cwiseAbs2();
    ee_error_max_ = ee_error_max_.cwiseMax(e);
    ++ee_ticks_;
  }

  // Stability over the window.
  ++m_.state_ticks;
  if (stance.size() == 2) ++two_foot_ticks_;
  if (stance.size() >= 3) ++m_.three_four_feet_ticks;
  if (std::isfinite(margin)) {
    ++m_.zmp_ticks;
    margin_sum_ += margin;
    m_.min_margin_m = std::min(m_.min_margin_m, margin);
    if (margin < th.violation_margin_m) {
      ++m_.violation_ticks;
      if (stance.size() >= 3) ++m_.three_four_feet_violation_ticks;
    }
  } else {
    ++m_.no_support_ticks;
    ++m_.violation_ticks;
  }
  track_pulses(t, truth ? truth->force.norm() : 0.0, base.roll, base.pitch);
  const double pitch = base.pitch * kRadToDeg, roll = base.roll * kRadToDeg;
  pitch_sq_ += pitch * pitch;
  roll_sq_ += roll * roll;
  ++attitude_ticks_;

  const PlanSample* plan = latest_at(plans_, s.utime);
  double effort = std::numeric_limits<double>::quiet_NaN();
  std::array<double, kNumLegs> grf_z{};
  if (plan) {
    effort = 0.0;
    for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
      grf_z[leg] = plan->grf[3 * leg + 2];
      if (plan->contact[leg]) effort += std::hypot(plan->grf[3 * leg], plan->grf[3 * leg + 1]);
    }
    grf_sum_ += effort;
    grf_peak_ = std::max(grf_peak_, effort);
    ++grf_ticks_;
  }

  if (p_.record_series) {
    series_.ticks.push_back({t, margin, zmp_xy, static_cast<int>(stance.size()), pitch, roll, height, grf_z, effort,
                             tracking ? ee : Vec3::Constant(std::numeric_limits<double>::quiet_NaN()),
                             tracking ? ee_ref->position : Vec3::Constant(std::numeric_limits<double>::quiet_NaN()),
                             have_arm_ ? arm_q_ : Vec3::Constant(std::numeric_limits<double>::quiet_NaN())});
    if (!polygon_xy.empty() && (contact != last_contact_ || t - last_polygon_t_ >= kPolygonEvery_s)) {
      series_.polygons.push_back({t, polygon_xy});
      last_polygon_t_ = t;
    }
    last_contact_ = contact;
  }
}

void SessionChecker::track_pulses(double t, double ee_force, double roll, double pitch) {
  const bool pushing = ee_force > kPulseForce_n;
  if (pushing && std::isnan(pulse_start_t_)) pulse_start_t_ = t;
  if (!pushing && !std::isnan(pulse_start_t_)) {
    if (t - pulse_start_t_ <= kMaxPulse_s + 1e-9) {  // a pulse, not a sinusoid's half wave or a pull
      m_.pulse_end_s.push_back(t);
      m_.pulse_recovery_s.push_back(std::numeric_limits<double>::quiet_NaN());
      unrecovered_pulses_.push_back(m_.pulse_recovery_s.size() - 1);
    }
    pulse_start_t_ = std::numeric_limits<double>::quiet_NaN();
  }
  if (std::abs(roll) < kRecoveredTilt_rad && std::abs(pitch) < kRecoveredTilt_rad) {
    for (std::size_t i : unrecovered_pulses_) m_.pulse_recovery_s[i] = t - m_.pulse_end_s[i];
    unrecovered_pulses_.clear();
  }
}

void SessionChecker::resolve_plan_comparisons(bool final) {
  while (!plans_to_compare_.empty()) {
    const PlanSample& p = plans_to_compare_.front();
    if (p.state_utime > last_evaluated_utime_ && !final) break;  // its state is not evaluated yet
    for (const auto& [utime, margin] : recent_margins_) {
      if (utime == p.state_utime && std::isfinite(margin) && std::isfinite(p.margin)) {
        disagreement_sum_ += std::abs(p.margin - margin);
        ++disagreement_count_;
      }
    }
    plans_to_compare_.pop_front();
  }
}

Verdict SessionChecker::finish() {
  if (have_pending_) evaluate(pending_);
  have_pending_ = false;
  resolve_plan_comparisons(true);
  const Thresholds& th = p_.thresholds;

  Verdict v;
  v.warnings = warnings_;
  if (have_first_ && m_.state_ticks == 0) {
    v.warnings.push_back("no state tick between window_start_s = " + std::to_string(th.window_start_s) +
                         " s and the end (or a fall): the stability metrics are empty");
  }
  Metrics& m = m_;
  m.duration_s = have_first_ ? seconds(last_state_utime_ - first_utime_) : 0.0;
  const double ticks = static_cast<double>(std::max(m.state_ticks, 1L));
  // An empty window (every tick before window_start_s or after a fall) has no stability figures.
  const double none = std::numeric_limits<double>::quiet_NaN();
  m.violation_percent = m.state_ticks ? 100.0 * static_cast<double>(m.violation_ticks) / ticks : none;
  if (m.zmp_ticks == 0) m.min_margin_m = std::numeric_limits<double>::quiet_NaN();
  m.mean_margin_m = m.zmp_ticks ? margin_sum_ / static_cast<double>(m.zmp_ticks) : std::numeric_limits<double>::quiet_NaN();
  m.two_foot_support_percent = 100.0 * static_cast<double>(two_foot_ticks_) / ticks;
  m.two_foot_support_s = m.state_ticks ? m.two_foot_support_percent / 100.0 * m.duration_s : 0.0;
  m.rms_pitch_deg = attitude_ticks_ ? std::sqrt(pitch_sq_ / static_cast<double>(attitude_ticks_)) : none;
  m.rms_roll_deg = attitude_ticks_ ? std::sqrt(roll_sq_ / static_cast<double>(attitude_ticks_)) : none;
  if (!m.state_ticks) m.two_foot_support_percent = none;
  if (m.three_four_feet_ticks) {
    m.violation_percent_three_four_feet = 100.0 * static_cast<double>(m.three_four_feet_violation_ticks) /
                                          static_cast<double>(m.three_four_feet_ticks);
  }
  for (double r : m.pulse_recovery_s) {
    // One pulse not back by the end (NaN) makes the largest recovery unknown too.
    m.max_pulse_recovery_s = std::isnan(r) || (m.max_pulse_recovery_s && std::isnan(*m.max_pulse_recovery_s))
                                 ? std::numeric_limits<double>::quiet_NaN()
                                 : std::max(m.max_pulse_recovery_s.value_or(0.0), r);
  }
  if (grf_ticks_) {
    m.grf_effort_n = grf_sum_ / static_cast<double>(grf_ticks_);
    m.peak_grf_effort_n = grf_peak_;
  }
  if (m.plans) {
    m.deadline_miss_percent = 100.0 * static_cast<double>(m.deadline_misses) / static_cast<double>(m.plans);
    m.solver_failure_percent = 100.0 * static_cast<double>(m.solver_failures) / static_cast<double>(m.plans);
  }
  if (observer_ticks_) m.observer_rms_error_n = std::sqrt(observer_sq_ / static_cast<double>(observer_ticks_));
  if (ee_ticks_) {
    const Vec3 rms = (ee_error_sq_ / static_cast<double>(ee_ticks_)).cwiseSqrt();
    m.eef_rms_error_m = std::array<double, 3>{rms.x(), rms.y(), rms.z()};
    m.eef_max_error_m = std::array<double, 3>{ee_error_max_.x(), ee_error_max_.y(), ee_error_max_.z()};
  }
  if (disagreement_count_) m.controller_margin_disagreement_m = disagreement_sum_ / static_cast<double>(disagreement_count_);
  if (!std::isfinite(m.min_base_height_m)) m.min_base_height_m = std::numeric_limits<double>::quiet_NaN();

  auto upper = [&v](std::string name, double value, double threshold, std::string unit) {
    v.invariants.push_back({std::move(name), value, threshold, true, value <= threshold, std::move(unit)});
  };
  auto lower = [&v](std::string name, double value, double threshold, std::string unit) {
    v.invariants.push_back({std::move(name), value, threshold, false, value >= threshold, std::move(unit)});
  };
  auto count = [](long c) { return static_cast<double>(c); };
  upper("violation_percent", m.violation_percent, th.max_violation_percent, "%");
  lower("min_margin_m", m.zmp_ticks ? m.min_margin_m : -std::numeric_limits<double>::infinity(), th.min_margin_m, "m");
  upper("rms_pitch_deg", m.rms_pitch_deg, th.max_rms_pitch_deg, "deg");
  upper("rms_roll_deg", m.rms_roll_deg, th.max_rms_roll_deg, "deg");
  if (m.grf_effort_n) upper("grf_effort_n", *m.grf_effort_n, th.max_grf_effort_n, "N");
  if (m.plans) {
    upper("friction_cone_violations", count(m.friction_cone_violations), th.max_friction_cone_violations, "forces");
    upper("unilateral_violations", count(m.unilateral_violations), th.max_unilateral_violations, "forces");
    upper("deadline_miss_percent", *m.deadline_miss_percent, th.max_deadline_miss_percent, "%");
    upper("solver_failure_percent", *m.solver_failure_percent, th.max_solver_failure_percent, "%");
  }
  upper("torque_limit_violations", count(m.torque_limit_violations), th.max_torque_limit_violations, "ticks");
  upper("position_limit_violations", count(m.position_limit_violations), th.max_position_limit_violations, "ticks");
  upper("state_gaps", count(m.state_gaps), th.max_state_gaps, "gaps");
  upper("state_out_of_order", count(m.state_out_of_order), 0, "messages");
  if (m.max_state_staleness_s) upper("max_state_staleness_s", *m.max_state_staleness_s, th.max_state_staleness_s, "s");
  if (m.observer_rms_error_n) upper("observer_rms_error_n", *m.observer_rms_error_n, th.max_observer_rms_error_n, "N");
  if (m.controller_margin_disagreement_m) {
    upper("controller_margin_disagreement_m", *m.controller_margin_disagreement_m, th.max_controller_disagreement_m, "m");
  }
  upper("fell", m.fell ? 1.0 : 0.0, 0.0, "");
  v.pass = std::all_of(v.invariants.begin(), v.invariants.end(), [](const Invariant& i) { return i.pass; });
  v.metrics = m;
  return v;
}

}  // namespace zimp::checks
