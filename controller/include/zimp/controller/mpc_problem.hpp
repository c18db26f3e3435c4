#pragma once
// A linear-quadratic optimal control problem with soft rows, as plain data, and the interface
// every solver implements (Ipopt today; a structured sub-millisecond solver later).
//
// Stage k = 0..N-1 (x_0 given):
//   x_{k+1} = A_k x_k + B_k u_k + c_k
//   cost    (x_{k+1} - xr_k)' diag(q_k) (x_{k+1} - xr_k) + (u_k - ur_k)' diag(r_k) (u_k - ur_k)
//           + (Y_k x_{k+1} - yr_k)' diag(w_k) (Y_k x_{k+1} - yr_k)     (an output cost; none when Y_k is empty)
//           + slack_linear s_k + slack_quadratic s_k^2
//   bounds  u_lower <= u_k <= u_upper                    (equal bounds fix an input, e.g. a swing foot)
//   hard    hard.lower <= hard.cx x_k + hard.cu u_k <= hard.upper   (friction pyramid)
//   soft    soft.cx x_k + soft.cu u_k + s_k >= soft.lower, s_k >= 0 (ZMP rows, one slack a stage)
// Nothing here knows what the state means, so the ARMPC (state augmented with the arm's q, dq)
// is another builder of the same problem, not another solver.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace zimp::controller {

struct LinearRows {
  Eigen::MatrixXd cx;  // rows x nx (may be all zero)
  Eigen::MatrixXd cu;  // rows x nu
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;  // unused for soft rows
  int rows() const { return static_cast<int>(cu.rows()); }
};

struct MpcStage {
  Eigen::MatrixXd a, b;
  Eigen::VectorXd c;
  Eigen::VectorXd q_diag, x_ref;
  Eigen::VectorXd r_diag, u_ref;
  // Output cost on x_{k+1}: outputs y = y_map x (ny x nx; an end-effector position through the
  // linearised kinematics) held near y_ref with weights y_weight. ny = 0 (the default): none.
  Eigen::MatrixXd y_map;
  Eigen::VectorXd y_ref, y_weight;
  int outputs() const { return static_cast<int>(y_map.rows()); }
  Eigen::VectorXd u_lower, u_upper;
  LinearRows hard;
  LinearRows soft;
  double slack_linear = 0.0;
  double slack_quadratic = 1.0;
};

struct MpcProblem {
  Eigen::VectorXd x0;
  std::vector<MpcStage> stages;
  int nx() const { return static_cast<int>(x0.size()); }
  int nu() const { return stages.empty() ? 0 : static_cast<int>(stages.front().b.cols()); }
  int horizon() const { return static_cast<int>(stages.size()); }
};

// Primal trajectory: x[k] = x_{k+1} (k = 0..N-1), u[k] = u_k, slack[k] = s_k.
struct MpcTrajectory {
  std::vector<Eigen::VectorXd> x, u;
  std::vector<double> slack;
  bool empty() const { return u.empty(); }
};

// The previous solution moved one stage ahead, as the initial guess (empty: the solver's own).
struct WarmStart {
  MpcTrajectory guess;
};

enum class SolveStatus { Ok, MaxIterations, Infeasible, Failed };
const char* to_string(SolveStatus s);

struct SolveResult {
  SolveStatus status = SolveStatus::Failed;
  int iterations = 0;
  double objective = 0.0;
  MpcTrajectory solution;
  std::string message;  // the solver's own words on failure
};

class MpcSolver {
 public:
  virtual ~MpcSolver() = default;
  // Deterministic: the same problem and warm start give the same result. Must not throw.
  virtual SolveResult solve(const MpcProblem& problem, const WarmStart& warm) const = 0;
  virtual std::string name() const = 0;
};

// Checks dimensions of every stage against x0 and stage 0, that the data is finite (bounds may
// be +-1e20, none) and the cost convex; an empty string when it is.
std::string validate_problem(const MpcProblem& problem);

// The problem's cost at a trajectory (what IpoptMpcSolver minimises, term for term). Allocates
// nothing.
double mpc_objective(const MpcProblem& problem, const MpcTrajectory& trajectory);

// How far a trajectory is from satisfying the problem, each the largest violation of its kind
// (0 when satisfied): what two solvers' answers are checked with.
struct MpcViolation {
  double dynamics = 0.0;  // |A x_k + B u_k + c - x_{k+1}|
  double bounds = 0.0;    // inputs outside [lower, upper]
  double hard_rows = 0.0;
  double soft_rows = 0.0; // a soft row not met even with its stage's slack, or a negative slack
  double max() const;
};
MpcViolation mpc_violation(const MpcProblem& problem, const MpcTrajectory& trajectory);

// The warm start for a solve `elapsed_s` after the one that gave `solution` (nodes `dt` apart):
// node k of the new horizon takes the old trajectory at its own time, k dt + elapsed_s, the
// inputs of the old node covering the new node's middle and the states interpolated; past the
// old horizon's end the last node is held. elapsed_s = dt drops exactly one node.
WarmStart shift_solution(const MpcTrajectory& solution, double elapsed_s, double dt);

}  // namespace zimp::controller
