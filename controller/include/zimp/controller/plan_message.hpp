#pragma once
// ZIMP_PLAN from a solved (or failed) SRBD problem.

#include <string>
#include <vector>

#include "zimp/controller/srbd_mpc.hpp"
#include "zimp/plan_t.hpp"

namespace zimp::controller {

// Node k holds the state at its start (k = 0: the measured x0), the force over it, the predicted
// ZMP (centre of pressure of that force) with its margin, and the slack used. solve_time_s is 0:
// the shell measures it and fills it in (step() never reads a clock).
plan_t make_plan_message(const MpcParams& mpc, const std::string& solver, const SrbdState& x0,
                         const std::vector<SrbdStage>& stages, const SolveResult& result, int64_t utime, int64_t seq);

int8_t plan_status(SolveStatus s);

}  // namespace zimp::controller
