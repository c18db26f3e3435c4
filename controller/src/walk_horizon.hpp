#pragma once
// Walking, stage 3: the MPC horizon. Contacts, foot positions and the swayed CoM reference of
// every node, for build_srbd_problem (srbd_mpc.hpp).

#include <vector>

#include "zimp/controller/srbd_mpc.hpp"
#include "zimp/controller/step.hpp"

namespace zimp::controller {

struct Horizon {
  std::vector<SrbdStage> stages;
};

// The horizon from time t and the MPC's start state x0, with the disturbance d held over it.
Horizon plan_horizon(const ControllerParams& p, const ControllerState& state, const BodyState& body, const SrbdState& x0,
                     const Disturbance& d, double t);

}  // namespace zimp::controller
