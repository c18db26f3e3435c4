#pragma once
// The MpcSolver a config names (mpc.solver), made ready for its horizon.

#include <memory>

#include "zimp/controller/controller_params.hpp"
#include "zimp/controller/mpc_problem.hpp"

namespace zimp::controller {

std::unique_ptr<MpcSolver> make_mpc_solver(const MpcParams& mpc);

}  // namespace zimp::controller
