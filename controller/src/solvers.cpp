#include "zimp/controller/solvers.hpp"

#include "zimp/controller/ipopt_solver.hpp"
#include "zimp/controller/structured_solver.hpp"

namespace zimp::controller {

std::unique_ptr<MpcSolver> make_mpc_solver(const MpcParams& mpc) {
  switch (mpc.solver) {
    case MpcSolverKind::Ipopt: return std::make_unique<IpoptMpcSolver>();
    case MpcSolverKind::Structured: break;
  }
  auto solver = std::make_unique<StructuredMpcSolver>();
  solver->reserve(mpc.horizon);  // the workspace is sized once, not inside the first solve
  return solver;
}

}  // namespace zimp::controller
