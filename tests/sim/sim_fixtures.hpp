#pragma once
// Stock plant configurations for the sim tests (robot and arm from datasets/configs).
#include "../core/test_configs.hpp"
#include "zimp/core/arm_modes.hpp"
#include "zimp/sim/plant.hpp"
#include "zimp/sim/standing_pd.hpp"

namespace zimp::test {

inline sim::PlantConfig stock_plant_config(double payload_kg, ArmRegime regime = ArmRegime::CD) {
  return sim::make_plant_config(stock_robot(), stock_arm(), payload_kg, regime);
}

// Runs the standing PD for `seconds` with a force profile at the end-effector.
template <typename Force>
void stand(const sim::Plant& plant, sim::PlantState& state, double seconds, Force force) {
  const sim::JointCommand cmd = sim::standing_pd_command(plant);
  const int ticks = static_cast<int>(seconds / plant.tick_seconds() + 0.5);
  for (int k = 0; k < ticks; ++k) sim::step_tick(plant, state, cmd, force(state.time()));
}

}  // namespace zimp::test
