// controller_walk: one closed-loop walk of the controller on the MuJoCo plant, in-process
// (an experiment command, not a ctest). Prints one JSON document with the measured figures.
//   controller_walk [--gait FILE] [--payload KG] [--regime ud|cd|od] [--speed MPS] [--duration S] [--rough]
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "closed_loop.hpp"
#include "controller_fixtures.hpp"

#include "zimp/core/config.hpp"

int main(int argc, char** argv) {
  CLI::App app{"controller_walk: the controller's step() closed around the MuJoCo plant in one process"};
  zimp::test::WalkRun run;
  std::string regime = "cd", config = zimp::test::stock_config("controller.yaml");
  app.add_option("--config", config, "controller YAML");
  app.add_option("--gait", run.gait_file, "gait file in datasets/configs");
  app.add_option("--payload", run.payload_kg, "payload, kg");
  app.add_option("--regime", regime, "ud, cd or od");
  app.add_option("--speed", run.speed, "forward speed, m/s");
  app.add_option("--duration", run.duration_s, "walking time, s");
  app.add_option("--trace", run.trace_every_s, "print the state to stderr every S seconds");
  bool rough = false;
  app.add_flag("--rough", rough, "rough ground (the damping campaign's: seed 3, amplitude 0.03 m, wavelength 0.4 m)");
  app.add_option("--terrain-seed", run.terrain.seed, "rough ground: seed");
  app.add_option("--terrain-amplitude", run.terrain.amplitude, "rough ground: peak height, m");
  app.add_option("--terrain-wavelength", run.terrain.wavelength, "rough ground: control point spacing, m");
  run.terrain.seed = 3;
  run.terrain.amplitude = 0.03;
  run.terrain.wavelength = 0.4;
  CLI11_PARSE(app, argc, argv);
  if (rough) run.terrain.kind = zimp::sim::TerrainKind::Rough;
  try {
    run.regime = zimp::parse_regime(regime, "--regime", "regime");
    const auto params = zimp::controller::load_controller_params(config, "", zimp::test::stock_config(run.gait_file));
    const zimp::test::WalkResult r = zimp::test::run_walk(params, run);
    nlohmann::json j = {{"gait", run.gait_file},
                        {"payload_kg", run.payload_kg},
                        {"regime", regime},
                        {"speed_command", run.speed},
                        {"duration_s", run.duration_s},
                        {"terrain", zimp::sim::describe(run.terrain)},
                        {"fell", r.fell},
                        {"fell_at_s", r.fell_at_s},
                        {"safe_mode", r.safe_mode},
                        {"walked_s", r.walked_s},
                        {"mean_forward_speed", r.mean_forward_speed},
                        {"base_height_min", r.min_base_height},
                        {"base_height_max", r.max_base_height},
                        {"max_abs_roll_deg", r.max_abs_roll_deg},
                        {"max_abs_pitch_deg", r.max_abs_pitch_deg},
                        {"rms_roll_deg", r.rms_roll_deg},
                        {"rms_pitch_deg", r.rms_pitch_deg},
                        {"margin_violation_pct", r.margin_violation_pct},
                        {"min_margin", r.min_margin},
                        {"mean_margin", r.mean_margin},
                        {"solves", r.solves},
                        {"solve_failures", r.solve_failures},
                        {"wall_s", r.sim_wall_s}};
    std::cout << j.dump(2) << "\n";
    return r.fell ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
