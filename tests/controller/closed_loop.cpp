#include "closed_loop.hpp"

#include <chrono>
#include <cstdio>
#include <cmath>

#include "../core/test_configs.hpp"
#include "zimp/channels.hpp"
#include "zimp/controller/solvers.hpp"
#include "zimp/controller/step.hpp"
#include "zimp/core/arm_modes.hpp"
#include "zimp/core/leg_kinematics.hpp"
#include "zimp/core/support_polygon.hpp"
#include "zimp/sim/plant.hpp"

namespace zimp::test {
namespace {

using sim::Plant;
using sim::PlantState;

aliengo_state_t read_state(const Plant& plant, const PlantState& ps, int64_t seq, int64_t utime) {
  aliengo_state_t s{};
  s.utime = utime;
  s.seq = seq;
  s.base_source = aliengo_state_t::BASE_FROM_SIMULATOR;
  const Vec3 p = sim::base_position(plant, ps);
  const Quat q = sim::base_orientation(plant, ps);
  const Vec3 v = sim::base_linear_velocity(plant, ps);
  const Vec3 w = sim::base_angular_velocity(plant, ps);
  const Vec3 acc = sim::imu_accelerometer(plant, ps);
  const Vec3 gyro = sim::imu_gyro(plant, ps);
  for (int i = 0; i < 3; ++i) {
    s.base_position[i] = p[i];
    s.base_linear_velocity[i] = v[i];
    s.base_angular_velocity[i] = w[i];
    s.imu_gyro[i] = gyro[i];
    s.imu_accel[i] = acc[i];
  }
  const double quat[4] = {q.w(), q.x(), q.y(), q.z()};
  for (int i = 0; i < 4; ++i) s.base_orientation[i] = s.imu_orientation[i] = quat[i];
  const sim::LegVector lq = sim::leg_positions(plant, ps), ldq = sim::leg_velocities(plant, ps);
  for (int i = 0; i < 12; ++i) {
    s.q[i] = lq[static_cast<std::size_t>(i)];
    s.dq[i] = ldq[static_cast<std::size_t>(i)];
    s.tau_est[i] = ps.applied_torque[static_cast<std::size_t>(i)];
  }
  const sim::FootContacts fc = sim::foot_contacts(plant, ps);
  for (int l = 0; l < 4; ++l) {
    s.foot_contact[l] = fc.touching[static_cast<std::size_t>(l)];
    s.foot_force[l] = fc.normal_force[static_cast<std::size_t>(l)];
  }
  s.n_inputs = 0;
  return s;
}

double contact_margin(const sim::FootContacts& fc) {
  std::array<Vec3, kNumLegs> pts{};
  std::array<bool, kNumLegs> on{};
  for (std::size_t l = 0; l < 4; ++l) {
    pts[l] = fc.point[l];
    on[l] = fc.touching[l];
  }
  const Vec2 cop = sim::centre_of_pressure(fc);
  if (!cop.allFinite()) return std::nan("");
  return support_polygon_margin(support_polygon(pts, on), cop);
}

}  // namespace

WalkResult run_walk(const controller::ControllerParams& given, const WalkRun& run) {
  // The operator tells the controller the payload it carries: the static arm wrench's.
  controller::ControllerParams params = given;
  params.arm_load = controller::static_arm_load(stock_arm(), run.payload_kg);
  const Plant plant(sim::make_plant_config(params.robot, stock_arm(), run.payload_kg, run.regime, run.terrain));
  // The map zimp-sim publishes on ZIMP_TERRAIN (same resolution and flat extent), given once.
  terrain_t terrain{};
  terrain.seq = 0;
  terrain.utime = 1'000'000;
  terrain.source = sim::describe(run.terrain);
  terrain.resolution = 0.05;
  terrain.octree = sim::terrain_octree_bytes(plant.height_map(), terrain.resolution, 3.0);
  terrain.n_bytes = static_cast<int32_t>(terrain.octree.size());
  PlantState ps = sim::make_state(plant);
  controller::ControllerState cs;
  const std::unique_ptr<controller::MpcSolver> stock_solver = controller::make_mpc_solver(params.mpc);
  const controller::MpcSolver& solver = run.solver != nullptr ? *run.solver : *stock_solver;
  WalkResult r;

  teleop_t start{};
  start.seq = 0;
  start.command = teleop_t::COMMAND_START;
  start.base_velocity[0] = run.speed;
  start.base_velocity[1] = run.lateral_speed;
  start.base_velocity[2] = run.yaw_rate;
  const int ticks_stand = static_cast<int>(run.stand_s * 500);
  const int ticks = ticks_stand + static_cast<int>(run.duration_s * 500);
  double x_measure_start = 0, y_measure_start = 0, t_measure_start = -1;
  double yaw_unwrapped = 0, last_yaw = 0, yaw_measure_start = 0;
  double roll_sq = 0, pitch_sq = 0, margin_sum = 0;
  int walk_ticks = 0, violations = 0, margin_ticks = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  for (int k = 0; k < ticks; ++k) {
    const int64_t utime = 1'000'000 + 2000LL * k;
    aliengo_state_t s = read_state(plant, ps, k, utime);
    controller::ControllerInputs in{&s, nullptr, nullptr, k >= ticks_stand ? &start : nullptr, k == 0 ? &terrain : nullptr, std::nullopt};
    const controller::ControllerOutputs out = controller::step(params, cs, in, solver);
    for (const event_t& e : out.events) {
      if (e.kind == "safe_mode" && r.safe_mode.empty()) r.safe_mode = e.text;
    }
    if (out.plan) {
      ++r.solves;
      r.solve_failures += out.plan->solver_status == plan_t::STATUS_OK ? 0 : 1;
    }
    sim::JointCommand jc;
    for (std::size_t i = 0; i < 12; ++i) {
      jc.q_des[i] = out.command.q_des[i];
      jc.dq_des[i] = out.command.dq_des[i];
      jc.kp[i] = out.command.kp[i];
      jc.kd[i] = out.command.kd[i];
      jc.tau_ff[i] = out.command.tau_ff[i];
    }
    if (run.trace_every_s > 0 && k % std::max(1, static_cast<int>(run.trace_every_s * 500)) == 0) {
      const Vec3 p = sim::base_position(plant, ps);
      const Vec3 rpy = controller::rpy_from_rotation(sim::base_orientation(plant, ps).toRotationMatrix());
      const sim::FootContacts fc = sim::foot_contacts(plant, ps);
      std::fprintf(stderr, "t %6.3f mode %d p %6.3f %6.3f %5.3f rpy %6.1f %6.1f %6.1f touch %d%d%d%d fz", (k - ticks_stand) * 0.002,
                   out.command.mode, p.x(), p.y(), p.z(), rpy.x() * 57.3, rpy.y() * 57.3, rpy.z() * 57.3, fc.touching[0],
                   fc.touching[1], fc.touching[2], fc.touching[3]);
      for (int l = 0; l < 4; ++l) std::fprintf(stderr, " %5.1f", fc.force[static_cast<std::size_t>(l)].z());
      std::fprintf(stderr, " | cmd");
      if (cs.walk.plan.valid) {
        const auto& u = cs.walk.plan.trajectory.u[0];
        for (int l = 0; l < 4; ++l) std::fprintf(stderr, " %5.1f", u[3 * l + 2]);
        const auto& tr = cs.walk.plan.trajectory;
        double smax = 0;
        for (double v : tr.slack) smax = std::max(smax, v);
        std::fprintf(stderr, " slack0 %.3f max %.3f z1 %.3f zN %.3f y1 %.3f yN %.3f", tr.slack[0], smax, tr.x[0][2],
                     tr.x.back()[2], tr.x[0][1], tr.x.back()[1]);
      }
      // Where the whole system's CoM and the contact CoP are, the reference, and each foot
      // (measured) beside its planned foothold while it swings.
      const Vec3 com = sim::system_com(ps);
      const Vec2 cop = sim::centre_of_pressure(fc);
      std::fprintf(stderr, " | com %6.3f %6.3f cop %6.3f %6.3f ref %6.3f %6.3f feet", com.x(), com.y(), cop.x(), cop.y(),
                   cs.walk.reference_position.x(), cs.walk.reference_position.y());
      const sim::LegVector lq = sim::leg_positions(plant, ps);
      for (int l = 0; l < 4; ++l) {
        const Leg leg = static_cast<Leg>(l);
        const Vec3 q(lq[3 * static_cast<std::size_t>(l)], lq[3 * static_cast<std::size_t>(l) + 1], lq[3 * static_cast<std::size_t>(l) + 2]);
        const Vec3 f = p + sim::base_orientation(plant, ps) * leg_foot_position(params.robot, leg, q);
        const auto& sw = cs.walk.legs[static_cast<std::size_t>(l)];
        std::fprintf(stderr, " [%5.2f %5.2f %5.3f", f.x(), f.y(), f.z());
        if (sw.swinging) std::fprintf(stderr, " -> %5.2f %5.2f", sw.foothold.x(), sw.foothold.y());
        std::fprintf(stderr, "]");
      }
      std::fprintf(stderr, "\n");
    }
    const Vec3 push = k >= ticks_stand ? sim::disturbance_force(run.disturbances, (k - ticks_stand) * 0.002) : Vec3::Zero();
    sim::step_tick(plant, ps, jc, push);
    if (sim::has_fallen(plant, ps) || !r.safe_mode.empty()) {
      r.fell = true;
      r.fell_at_s = (k - ticks_stand) * 0.002;
      break;
    }
    if (k < ticks_stand) continue;
    const double t_walk = (k - ticks_stand) * 0.002;
    const Vec3 p = sim::base_position(plant, ps);
    const Vec3 rpy = controller::rpy_from_rotation(sim::base_orientation(plant, ps).toRotationMatrix());
    yaw_unwrapped += walk_ticks == 0 ? 0.0 : std::remainder(rpy.z() - last_yaw, 2 * M_PI);
    last_yaw = rpy.z();
    ++walk_ticks;
    r.walked_s = t_walk;
    if (t_walk >= 2.0 && t_measure_start < 0) {
      t_measure_start = t_walk;
      x_measure_start = p.x();
      y_measure_start = p.y();
      yaw_measure_start = yaw_unwrapped;
    }
    if (t_measure_start >= 0 && t_walk > t_measure_start) {
      r.mean_forward_speed = (p.x() - x_measure_start) / (t_walk - t_measure_start);
      r.mean_lateral_speed = (p.y() - y_measure_start) / (t_walk - t_measure_start);
      r.mean_yaw_rate = (yaw_unwrapped - yaw_measure_start) / (t_walk - t_measure_start);
    }
    r.min_base_height = std::min(r.min_base_height, p.z());
    r.max_base_height = std::max(r.max_base_height, p.z());
    const double roll = rpy.x() * 180 / M_PI, pitch = rpy.y() * 180 / M_PI;
    r.max_abs_roll_deg = std::max(r.max_abs_roll_deg, std::abs(roll));
    r.max_abs_pitch_deg = std::max(r.max_abs_pitch_deg, std::abs(pitch));
    roll_sq += roll * roll;
    pitch_sq += pitch * pitch;
    const double margin = contact_margin(sim::foot_contacts(plant, ps));
    if (std::isfinite(margin)) {
      ++margin_ticks;
      margin_sum += margin;
      violations += margin < 0.04 ? 1 : 0;
      r.min_margin = std::min(r.min_margin, margin);
    }
  }
  r.sim_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (walk_ticks > 0) {
    r.rms_roll_deg = std::sqrt(roll_sq / walk_ticks);
    r.rms_pitch_deg = std::sqrt(pitch_sq / walk_ticks);
  }
  if (margin_ticks > 0) {
    r.mean_margin = margin_sum / margin_ticks;
    r.margin_violation_pct = 100.0 * violations / margin_ticks;
  }
  return r;
}

}  // namespace zimp::test
