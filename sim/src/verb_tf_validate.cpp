// zimp analyze tf-validate --payload KG --regime ud|cd|od [--out DIR] [--json]
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "zimp/common/config_files.hpp"
#include "zimp/common/figures.hpp"
#include "zimp/core/config.hpp"
#include "zimp/sim/tf_validation.hpp"
#include "zimp/sim/verbs.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"

namespace zimp::sim {
namespace {

constexpr double kPaperMatchPercent = 75.0;  // paper, Fig. 5a: "matches to about 75 %"

struct TfOptions {
  std::string robot_path;
  std::string arm_path;
  double payload_kg = std::nan("");
  std::string regime;
  std::string out_dir = "out/tf-validate";
  double min_match = -1e9;
  double amplitude = 5.0;
  double sweep_seconds = 40.0;
  bool json = false;
};

int run_tf_validate(const TfOptions& opt) {
  if (std::isnan(opt.payload_kg)) throw InputError("--payload: missing");
  if (!std::isfinite(opt.payload_kg) || opt.payload_kg < 0) throw InputError("--payload: must be a finite mass >= 0 kg");
  if (!(opt.amplitude > 0) || !std::isfinite(opt.amplitude)) throw InputError("--amplitude: must be > 0 N");
  if (!(opt.sweep_seconds >= 5.0)) throw InputError("--sweep-seconds: must be at least 5 s");
  TfValidationOptions o;
  o.regime = parse_regime(opt.regime, "command line", "--regime");
  o.payload_kg = opt.payload_kg;
  o.amplitude = opt.amplitude;
  o.sweep_seconds = opt.sweep_seconds;
  const RobotParams robot = load_robot_config(opt.robot_path);
  const ArmParams arm = load_arm_config(opt.arm_path);
  TfValidation v;
  try {
    v = validate_transfer_function(robot, arm, o);
  } catch (const std::invalid_argument& e) {
    throw InputError(opt.arm_path + ": " + e.what());
  } catch (const std::domain_error& e) {
    throw InputError(opt.arm_path + ": " + e.what());
  }

  make_directories(opt.out_dir);
  std::vector<double> sim_db, model_db;
  for (std::size_t i = 0; i < v.frequency_hz.size(); ++i) {
    sim_db.push_back(20.0 * std::log10(v.sim_magnitude[i]));
    model_db.push_back(20.0 * std::log10(v.model_magnitude[i]));
  }
  LinePlot plot;
  plot.title = "ZMP per end-effector force, fixed base, chirp 1-100 Hz, " + opt.regime + " arm, " +
               std::to_string(opt.payload_kg).substr(0, 4) + " kg";
  plot.x_label = "frequency (Hz)";
  plot.y_label = "|x_{zmp} / F_x| (dB re 1 m/N)";
  plot.log_x = true;
  plot.series = {{"simulated (MuJoCo contact ZMP)", v.frequency_hz, sim_db}, {"G(s), core reduced model", v.frequency_hz, model_db}};
  const std::string stem = opt.out_dir + "/tf_validate";
  write_line_plot(plot, stem);

  nlohmann::json bands = nlohmann::json::array();
  for (const TfBand& b : v.bands) {
    bands.push_back({{"f_low_hz", b.f_low}, {"f_high_hz", b.f_high}, {"sim_gain_db", b.sim_gain_db},
                     {"model_gain_db", b.model_gain_db}, {"agreement_percent", b.agreement_percent}});
  }
  const nlohmann::json out = {
      {"match_percent", v.match_percent},
      {"match_definition", "fit of the dB magnitude curve: 100 (1 - ||dB_sim - dB_G|| / ||dB_G - mean dB_G||)"},
      {"agreement_percent", v.agreement_percent},
      {"paper_match_percent", kPaperMatchPercent},
      {"bands", bands},
      {"payload_kg", opt.payload_kg},
      {"regime", opt.regime},
      {"model", {{"load_mass_kg", v.model.load_mass}, {"stiffness_n_per_m", v.model.stiffness},
                 {"damping_ns_per_m", v.model.damping}, {"load_height_m", v.model.load_height},
                 {"total_mass_kg", v.model.total_mass}}},
      {"figure", stem + ".png"},
      {"csv", stem + ".csv"}};
  if (opt.json) {
    print_json(out);
  } else {
    std::cout << "tf-validate " << opt.regime << " arm, " << opt.payload_kg << " kg: match " << v.match_percent
              << " % (paper about " << kPaperMatchPercent << " %), mean magnitude agreement " << v.agreement_percent
              << " %\n";
    for (const TfBand& b : v.bands) {
      std::cout << "  " << b.f_low << "-" << b.f_high << " Hz: sim " << b.sim_gain_db << " dB, G " << b.model_gain_db
                << " dB, agreement " << b.agreement_percent << " %\n";
    }
    std::cout << "wrote " << stem << ".png and " << stem << ".csv\n";
  }
  return v.match_percent >= opt.min_match ? kExitOk : kExitFailed;
}

}  // namespace

void register_analyze_verbs(CLI::App& analyze, int& exit_code) {
  auto opt = std::make_shared<TfOptions>();
  CLI::App* sub = analyze.add_subcommand(
      "tf-validate", "Paper Fig. 5a: G(s) against the simulator (fixed base, chirp at the end-effector)");
  opt->robot_path = default_config_dir() + "/aliengo.yaml";
  opt->arm_path = default_config_dir() + "/arm.yaml";
  sub->add_option("--payload", opt->payload_kg, "payload mass at the end-effector, kg")->required();
  sub->add_option("--regime", opt->regime, "arm regime: ud, cd or od")->required();
  sub->add_option("--robot", opt->robot_path, "robot config (YAML)")->capture_default_str();
  sub->add_option("--arm", opt->arm_path, "arm config (YAML)")->capture_default_str();
  sub->add_option("--out", opt->out_dir, "folder for tf_validate.png/.csv/.gp")->capture_default_str();
  sub->add_option("--amplitude", opt->amplitude, "chirp amplitude, N")->capture_default_str();
  sub->add_option("--sweep-seconds", opt->sweep_seconds, "duration of the 1-100 Hz sweep, s")->capture_default_str();
  sub->add_option("--min-match", opt->min_match, "exit 1 when match_percent is below this");
  sub->add_flag("--json", opt->json, "print one JSON document");
  sub->callback([opt, &exit_code] { exit_code = run_tf_validate(*opt); });
}

}  // namespace zimp::sim
