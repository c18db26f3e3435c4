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
  zimp::sim::PlantConfig c;
  c.robot = zimp::parse_robot_config(read("aliengo.yaml"), "aliengo.yaml");
  c.arm = zimp::parse_arm_config(read("arm.yaml"), "arm.yaml");
  c.arm_setup = zimp::make_arm_setup(c.arm, static_cast<double>(st.range(0)) / 10.0, zimp::ArmRegime::CD);
  if (st.range(1) != 0) {
    c.terrain.kind = zimp::sim::TerrainKind::Rough;
    c.terrain.seed = 3;
    c.terrain.amplitude = 0.03;
    c.terrain.wavelength = 0.4;
  }
  const zimp::sim::Plant plant(c);
  zimp::sim::PlantState s = zimp::sim::make_state(plant);
  const zimp::sim::JointCommand cmd = zimp::sim::standing_pd_command(plant);
  for (auto _ : st) zimp::sim::step_tick(plant, s, cmd, zimp::Vec3::Zero());
  st.counters["rtf"] = benchmark::Counter(plant.tick_seconds() * static_cast<double>(st.iterations()),
                                          benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlantTick)->ArgNames({"payload_dkg", "rough"})->Args({0, 0})->Args({25, 0})->Args({80, 0})->Args({25, 1});

}  // namespace

BENCHMARK_MAIN();
