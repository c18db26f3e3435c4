#pragma once
// Small MPC problems with known structure, and the comparison of two solvers' answers that
// `zimp analyze solvers` also makes (tolerances of issue 10: cost 1e-5 relative, forces 1e-3 N,
// violation 1e-6).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "zimp/controller/ipopt_solver.hpp"
#include "zimp/controller/srbd_mpc.hpp"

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
inline MpcProblem standing_srbd(const Contacts& contact, const Vec3& reference_offset, MpcParams m = {}) {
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
  o.tolerance = 1e-10;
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
