#pragma once
// Small MPC problems with known structure, and the comparison of two solvers' answers that
// `zimp analyze solvers` also makes (tolerances of issue 10: cost 1e-5 relative, forces 1e-3 N,
// violation 1e-6).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "zimp/controller/controller_params.hpp"
#include "zimp/controller/ipopt_solver.hpp"
#include "zimp/controller/srbd_mpc.hpp"

namespace zimp::test {

// An MPC parameter set for the solver and row tests, spelled out here (MpcParams has no values
// of its own; the stock controller.yaml is the walking controller's, tuned apart from these).
inline controller::MpcParams reference_mpc_params() {
  controller::MpcParams m;
  m.dt = 0.05;
  m.horizon = 20;
  m.update_every = 25;
  m.mass = 24.64;
  m.inertia = Vec3(0.2, 0.9, 0.9);
  m.com_offset = Vec3(0.008, 0.004, 0.0);
  m.mu = 0.6;
  m.fz_min = 5.0;
  m.fz_max = 250.0;
  m.zmp_margin = 0.04;
  m.base_height = 0.35;
  m.w_rpy = Vec3(200, 200, 50);
  m.w_pos = Vec3(20, 20, 500);
  m.w_omega = Vec3(1, 1, 1);
  m.w_vel = Vec3(10, 10, 10);
  m.w_force = 1e-5;
  m.slack_linear = 1e3;
  m.slack_quadratic = 1e5;
  m.max_position_lead = 0.1;
  m.sway_gain = 1.0;
  m.sway_time_constant_s = 0.15;
  m.sway_lead_s = 0.3;
  m.sway_lead_turn_s = 0.3;
  m.max_sway_onto_segment = 0.25;
  m.sway_centering = 0.5;
  m.sway_extra_inset = 0.01;
  return m;
}

}  // namespace zimp::test

namespace zimp::controller::mpc_fixtures {

inline LinearRows no_rows(int nx, int nu) {
  return {Eigen::MatrixXd::Zero(0, nx), Eigen::MatrixXd::Zero(0, nu), Eigen::VectorXd(0), Eigen::VectorXd(0)};
}

// x1 = x0 + u; cost q (x1 - r)^2 + w u^2; |u| <= u_max; soft row u + s >= soft_lo.
inline MpcProblem scalar(double x0, double r, double q, double w, double u_max, double soft_lo) {
  MpcProblem p;
  p.x0 = Eigen::VectorXd::Constant(1, x0);
  MpcStage s;
  s.a = Eigen::MatrixXd::Identity(1, 1);
  s.b = Eigen::MatrixXd::Identity(1, 1);
  s.c = Eigen::VectorXd::Zero(1);
  s.q_diag = Eigen::VectorXd::Constant(1, q);
  s.x_ref = Eigen::VectorXd::Constant(1, r);
  s.r_diag = Eigen::VectorXd::Constant(1, w);
  s.u_ref = Eigen::VectorXd::Zero(1);
  s.u_lower = Eigen::VectorXd::Constant(1, -u_max);
  s.u_upper = Eigen::VectorXd::Constant(1, u_max);
  s.hard = no_rows(1, 1);
  s.soft = {Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Identity(1, 1), Eigen::VectorXd::Constant(1, soft_lo),
            Eigen::VectorXd::Constant(1, 1e20)};
  s.slack_linear = 1.0;
  s.slack_quadratic = 10.0;
  p.stages = {s};
  return p;
}

// A double integrator (position, velocity; force input) over `horizon` stages of 0.1 s, from
// x0 = (1, 0) toward the origin; input bounds [u_min, u_max] (+-1e20: none), no rows.
inline MpcProblem double_integrator(int horizon, double u_max, double u_min) {
  const double dt = 0.1;
  MpcProblem p;
  p.x0 = Eigen::Vector2d(1.0, 0.0);
  MpcStage s;
  s.a = Eigen::Matrix2d::Identity();
  s.a(0, 1) = dt;
  s.b = Eigen::Vector2d(0.5 * dt * dt, dt);
  s.c = Eigen::VectorXd::Zero(2);
  s.q_diag = Eigen::Vector2d(1.0, 0.1);
  s.x_ref = Eigen::VectorXd::Zero(2);
  s.r_diag = Eigen::VectorXd::Constant(1, 0.01);
  s.u_ref = Eigen::VectorXd::Zero(1);
  s.u_lower = Eigen::VectorXd::Constant(1, u_min);
  s.u_upper = Eigen::VectorXd::Constant(1, u_max);
  s.hard = no_rows(2, 1);
  s.soft = no_rows(2, 1);
  s.slack_linear = 1.0;  // as the SRBD problem's: a slack with no soft row to serve rests at 0
  p.stages.assign(static_cast<std::size_t>(horizon), s);
  return p;
}

// The SRBD problem of a robot standing on the stock feet with `contact` at every node, its
// position reference moved by `reference_offset` (a large one asks for more than friction gives).
inline MpcProblem standing_srbd(const Contacts& contact, const Vec3& reference_offset,
                                MpcParams m = test::reference_mpc_params()) {
  m.com_offset = Vec3::Zero();
  const Feet feet{Vec3(0.24, -0.134, 0), Vec3(0.24, 0.134, 0), Vec3(-0.24, -0.134, 0), Vec3(-0.24, 0.134, 0)};
  SrbdStage st;
  st.contact = contact;
  st.feet = feet;
  st.reference.position = Vec3(0, 0, 0.35) + reference_offset;
  st.com_linearisation = Vec3(0, 0, 0.35);
  const SrbdState x0{Vec3(0, 0, 0.35), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  return build_srbd_problem(m, x0, std::vector<SrbdStage>(static_cast<std::size_t>(m.horizon), st), {});
}

// Ipopt converged far past the controller's tolerance: the reference answer for comparisons.
inline IpoptMpcSolver tight_ipopt() {
  IpoptOptions o;
  o.tolerance = 1e-12;
  o.max_iterations = 300;
  return IpoptMpcSolver(o);
}

inline ::testing::AssertionResult agree(const MpcProblem& p, const SolveResult& a, const SolveResult& b,
                                        double cost_rel = 1e-5, double input_abs = 1e-3, double violation = 1e-6) {
  const double fa = mpc_objective(p, a.solution), fb = mpc_objective(p, b.solution);
  const double rel = std::abs(fa - fb) / std::max(1.0, std::abs(fb));
  double du = 0.0;
  for (std::size_t k = 0; k < a.solution.u.size() && k < b.solution.u.size(); ++k) {
    du = std::max(du, (a.solution.u[k] - b.solution.u[k]).cwiseAbs().maxCoeff());
  }
  const double va = mpc_violation(p, a.solution).max();
  if (rel <= cost_rel && du <= input_abs && va <= violation) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "cost " << fa << " vs " << fb << " (rel " << rel << "), largest input difference "
                                       << du << ", violation " << va;
}

}  // namespace zimp::controller::mpc_fixtures
