// Real-time factor of the plant alone: one 500 Hz control tick (2 physics steps of 1 ms, the
// low-level PD, the forward pass for the readouts) with the standing PD, for each payload.
// Run: build/release/sim/sim_benchmark   (the "rtf" counter is simulated / wall seconds)
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "zimp/core/config.hpp"
#include "zimp/sim/standing_pd.hpp"

namespace {

std::string read(const std::string& name) {
  std::ifstream in(std::string(ZIMP_SOURCE_DIR) + "/datasets/configs/" + name);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void BM_PlantTick(benchmark::State& st) {
  const std::string arm_file = st.range(2) == 0 ? "arm.yaml" : "arm_rods.yaml";  // the stock arm, or the rods
  zimp::sim::TerrainSpec terrain;
  if (st.range(1) != 0) {
    terrain.kind = zimp::sim::TerrainKind::Rough;
    terrain.seed = 3;
    terrain.amplitude = 0.03;
    terrain.wavelength = 0.4;
  }
  const zimp::sim::Plant plant(zimp::sim::make_plant_config(zimp::parse_robot_config(read("aliengo.yaml"), "aliengo.yaml"),
                                                            zimp::parse_arm_config(read(arm_file), arm_file),
                                                            static_cast<double>(st.range(0)) / 10.0, zimp::ArmRegime::CD, terrain));
  zimp::sim::PlantState s = zimp::sim::make_state(plant);
  const zimp::sim::JointCommand cmd = zimp::sim::standing_pd_command(plant);
  for (auto _ : st) zimp::sim::step_tick(plant, s, cmd, zimp::Vec3::Zero());
  st.counters["rtf"] = benchmark::Counter(plant.tick_seconds() * static_cast<double>(st.iterations()),
                                          benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlantTick)
    ->ArgNames({"payload_dkg", "rough", "rods"})
    ->Args({0, 0, 0})
    ->Args({25, 0, 0})
    ->Args({80, 0, 0})
    ->Args({25, 1, 0})
    ->Args({25, 0, 1});

}  // namespace

BENCHMARK_MAIN();
