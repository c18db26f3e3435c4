#include "zimp/controller/leg_command.hpp"

namespace zimp::controller {

void set_leg_command(aliengo_command_t& c, Leg leg, const LegCommand& lc) {
  const int first = 3 * static_cast<int>(leg);
  for (int j = 0; j < 3; ++j) {
    c.q_des[first + j] = lc.q_des[j];
    c.dq_des[first + j] = lc.dq_des[j];
    c.kp[first + j] = lc.kp[j];
    c.kd[first + j] = lc.kd[j];
    c.tau_ff[first + j] = lc.tau_ff[j];
  }
}

}  // namespace zimp::controller
