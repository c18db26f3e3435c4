// zimp analyze bode | modes | advise: the loaded arm's modes and its ZMP transfer function.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "analyze_verbs.hpp"
#include "zimp/common/config_files.hpp"
#include "zimp/common/figures.hpp"
#include "zimp/core/arm_analysis.hpp"
#include "zimp/core/config.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"

namespace zimp::cli {
namespace {

struct ArmOptions {
  std::string arm_path;
  std::string robot_path;
  double payload_kg = std::nan("");
  std::string regime = "cd";
};

void add_arm_options(CLI::App* sub, ArmOptions& opt) {
  opt.arm_path = default_config_dir() + "/arm.yaml";
  opt.robot_path = default_config_dir() + "/aliengo.yaml";
  sub->add_option("--arm", opt.arm_path, "arm config (YAML)")->capture_default_str();
  sub->add_option("--robot", opt.robot_path, "robot config (YAML)")->capture_default_str();
  sub->add_option("--payload", opt.payload_kg, "payload mass at the end-effector, kg");
}

double checked_payload(double kg) {
  if (std::isnan(kg)) throw InputError("--payload: missing");
  if (!std::isfinite(kg) || kg < 0) throw InputError("--payload: must be a finite mass >= 0 kg");
  return kg;
}

ArmAnalysis analyze_from_options(const ArmOptions& opt, ArmRegime regime) {
  const RobotParams robot = load_robot_config(opt.robot_path);
  const ArmParams arm = load_arm_config(opt.arm_path);
  try {
    return analyze_arm(robot, arm, checked_payload(opt.payload_kg), regime);
  } catch (const std::invalid_argument& e) {
    throw InputError(opt.arm_path + ": " + e.what());
  } catch (const std::domain_error& e) {
    throw InputError(opt.arm_path + ": " + e.what());
  }
}

nlohmann::json vec_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json modes_json(const ArmAnalysis& a) {
  nlohmann::json modes = nlohmann::json::array();
  for (const ArmMode& m : a.modes) {
    modes.push_back({{"frequency_hz", m.frequency_hz},
                     {"damping_ratio", m.damping_ratio},
                     {"direction", to_string(m.direction)},
                     {"ee_shape", vec_json(m.ee_shape)},
                     {"joint_shape", vec_json(m.joint_shape)}});
  }
  return modes;
}

nlohmann::json bode_json(const BodeResponse& b) {
  return {{"frequency_hz", b.frequency_hz},
          {"magnitude", b.magnitude},
          {"phase_deg", b.phase_deg},
          {"peak_hz", b.peak_hz ? nlohmann::json(*b.peak_hz) : nlohmann::json(nullptr)},
          {"peak_gain_db", b.peak_gain_db}};
}

nlohmann::json reduced_json(const ReducedArmModel& r) {
  return {{"k_n_per_m", r.stiffness}, {"c_ns_per_m", r.damping}, {"load_mass_kg", r.load_mass},
          {"z_load_m", r.load_height}, {"total_mass_kg", r.total_mass}};
}

// ---- bode ----------------------------------------------------------------------------------

struct BodeOptions {
  ArmOptions arm;
  bool regime_given = false;
  double k = std::nan(""), c = std::nan(""), z_load = std::nan(""), total_mass = std::nan("");
  int points = 400;
  double step_frequency_hz = 0.0;  // > 0: mark the gait's fundamental and harmonics on the figure
  std::string out_dir;
  bool json = false;
};

void print_bode_text(const std::string& name, const ReducedArmModel& r, const BodeResponse& b) {
  std::cout << std::fixed << std::setprecision(3) << name << ": k = " << r.stiffness << " N/m, c = " << r.damping
            << " N s/m, m = " << r.load_mass << " kg, z_load = " << r.load_height << " m, m_tot = " << r.total_mass << " kg; ";
  if (b.peak_hz) {
    std::cout << "resonant peak at " << *b.peak_hz << " Hz, " << b.peak_gain_db << " dB above the 0.1 Hz gain\n";
  } else {
    std::cout << "no resonant peak\n";
  }
}

int run_bode(const BodeOptions& opt) {
  const bool explicit_values = !std::isnan(opt.k) || !std::isnan(opt.c) || !std::isnan(opt.z_load) || !std::isnan(opt.total_mass);
  if (explicit_values && opt.regime_given) throw InputError("--regime: give either --regime or explicit --k/--c/--z-load/--total-mass, not both");
  if (opt.points < 10 || opt.points > 100000) throw InputError("--points: must be between 10 and 100000");
  const std::vector<double> f = log_space(0.1, 100.0, opt.points);

  std::vector<std::pair<std::string, ReducedArmModel>> models;
  if (explicit_values) {
    ReducedArmModel r;
    auto need = [](double v, const char* name, bool allow_zero) {
      if (std::isnan(v)) throw InputError(std::string(name) + ": missing (explicit values need --k, --c, --payload, --z-load, --total-mass)");
      if (!std::isfinite(v) || v < 0 || (!allow_zero && v == 0)) throw InputError(std::string(name) + ": must be a finite value " + (allow_zero ? ">= 0" : "> 0"));
      return v;
    };
    r.stiffness = need(opt.k, "--k", false);
    r.damping = need(opt.c, "--c", true);
    r.load_mass = need(opt.arm.payload_kg, "--payload", false);
    r.load_height = need(opt.z_load, "--z-load", true);
    r.total_mass = need(opt.total_mass, "--total-mass", false);
    if (r.total_mass < r.load_mass) throw InputError("--total-mass: must include the payload (>= --payload)");
    models.emplace_back("explicit", r);
  } else {
    std::vector<ArmRegime> regimes;
    if (opt.arm.regime == "all") {
      regimes = {ArmRegime::UD, ArmRegime::CD, ArmRegime::OD};
    } else {
      try {
        regimes = {parse_regime(opt.arm.regime, "--regime", "--regime")};
      } catch (const ConfigError&) {
        throw InputError("--regime: unknown regime '" + opt.arm.regime + "' (expected ud, cd, od or all)");
      }
    }
    for (ArmRegime regime : regimes) models.emplace_back(to_string(regime), analyze_from_options(opt.arm, regime).reduced);
  }

  nlohmann::json out;
  LinePlot mag{"ZMP displacement per unit end-effector force, |G(j 2 pi f)|", "frequency [Hz]", "|G| [m/N]", true, true, {}, {}};
  for (const auto& [name, model] : models) {
    const BodeResponse b = bode(model, f);
    nlohmann::json j = bode_json(b);
    j["model"] = reduced_json(model);
    if (models.size() == 1) {
      out = j;
    } else {
      out["regimes"][name] = j;
    }
    if (!opt.json) print_bode_text(name, model, b);
    std::string upper = name;
    for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    mag.series.push_back({upper, b.frequency_hz, b.magnitude});
  }
  if (opt.step_frequency_hz < 0 || !std::isfinite(opt.step_frequency_hz)) throw InputError("--step-frequency: must be > 0 Hz");
  if (opt.step_frequency_hz > 0) {
    for (int k = 1; k <= 4; ++k) mag.vertical_markers.push_back(k * opt.step_frequency_hz);
    out["gait_harmonics_hz"] = mag.vertical_markers;
  }
  if (!opt.out_dir.empty()) {
    make_directories(opt.out_dir);
    if (!std::isnan(opt.arm.payload_kg)) {
      std::ostringstream t;
      t << mag.title << ", payload " << opt.arm.payload_kg << " kg";
      mag.title = t.str();
    }
    write_line_plot(mag, opt.out_dir + "/bode");
    out["figure"] = opt.out_dir + "/bode.png";
    out["csv"] = opt.out_dir + "/bode.csv";
    if (!opt.json) std::cout << "wrote " << opt.out_dir << "/bode.png and bode.csv\n";
  }
  if (opt.json) print_json(out);
  return kExitOk;
}

// ---- modes ---------------------------------------------------------------------------------

struct ModesOptions {
  ArmOptions arm;
  bool json = false;
};

int run_modes(const ModesOptions& opt) {
  ArmRegime configured;
  try {
    configured = parse_regime(opt.arm.regime, "--regime", "--regime");
  } catch (const ConfigError&) {
    throw InputError("--regime: unknown regime '" + opt.arm.regime + "' (expected ud, cd or od)");
  }
  const ArmAnalysis a = analyze_from_options(opt.arm, configured);
  nlohmann::json out;
  out["modes"] = modes_json(a);
  out["regime"] = to_string(a.regime);
  out["configured_regime"] = to_string(configured);
  out["dominant_mode"] = a.dominant_mode;
  out["q_nominal"] = vec_json(a.setup.q_nominal);
  out["spring_rest"] = vec_json(a.setup.springs.rest);
  out["stiffness"] = vec_json(a.setup.springs.stiffness);
  out["damping"] = vec_json(a.setup.springs.damping);
  out["equivalent"] = reduced_json(a.reduced);
  out["cartesian_stiffness_diag"] = vec_json(a.cartesian.stiffness.diagonal());
  out["cartesian_damping_diag"] = vec_json(a.cartesian.damping.diagonal());
  if (opt.json) {
    print_json(out);
  } else {
    std::cout << std::fixed << std::setprecision(3) << "payload " << a.setup.payload_kg << " kg, configured "
              << to_string(configured) << ", classified " << to_string(a.regime) << "\n";
    for (std::size_t i = 0; i < a.modes.size(); ++i) {
      std::cout << "  mode " << i << ": " << a.modes[i].frequency_hz << " Hz, zeta " << a.modes[i].damping_ratio << ", "
                << to_string(a.modes[i].direction) << (static_cast<int>(i) == a.dominant_mode ? "  <- dominant along x" : "") << "\n";
    }
  }
  return configured == a.regime ? kExitOk : kExitFailed;
}

// ---- advise --------------------------------------------------------------------------------

struct AdviseOptions {
  ArmOptions arm;
  double step_frequency_hz = std::nan("");
  int harmonics = 4;
  bool json = false;
};

int run_advise(const AdviseOptions& opt) {
  if (std::isnan(opt.step_frequency_hz)) throw InputError("--step-frequency: missing");
  if (!std::isfinite(opt.step_frequency_hz) || opt.step_frequency_hz <= 0) throw InputError("--step-frequency: must be > 0 Hz");
  const RobotParams robot = load_robot_config(opt.arm.robot_path);
  const ArmParams arm = load_arm_config(opt.arm.arm_path);
  ArmAnalysis cd;
  double c_critical = 0.0;
  try {
    cd = analyze_arm(robot, arm, checked_payload(opt.arm.payload_kg), ArmRegime::CD);
    c_critical = damping_for_ratio(arm, cd.setup.payload_kg, cd.setup.springs, cd.setup.q_nominal, kSagittalAxis, 1.0);
  } catch (const std::exception& e) {
    throw InputError(opt.arm.arm_path + ": " + e.what());
  }
  nlohmann::json modes = nlohmann::json::array();
  bool resonance_risk = false;
  for (const ArmMode& m : cd.modes) {
    nlohmann::json near = nlohmann::json::array();
    int nearest = 1;
    for (int k = 1; k <= opt.harmonics; ++k) {
      const double fk = k * opt.step_frequency_hz;
      near.push_back({{"order", k}, {"frequency_hz", fk}, {"distance_hz", m.frequency_hz - fk}, {"ratio", m.frequency_hz / fk}});
      if (std::abs(m.frequency_hz - fk) < std::abs(m.frequency_hz - nearest * opt.step_frequency_hz)) nearest = k;
    }
    const double rel = std::abs(m.frequency_hz / (nearest * opt.step_frequency_hz) - 1.0);
    modes.push_back({{"frequency_hz", m.frequency_hz}, {"direction", to_string(m.direction)}, {"harmonics", near},
                     {"nearest_harmonic", nearest}, {"relative_distance", rel}});
    resonance_risk = resonance_risk || rel < 0.2;
  }
  nlohmann::json out;
  out["payload_kg"] = cd.setup.payload_kg;
  out["step_frequency_hz"] = opt.step_frequency_hz;
  out["critical_joint_damping"] = c_critical;
  out["critical_damping_vector"] = {c_critical, c_critical, c_critical};
  out["stiffness"] = vec_json(cd.setup.springs.stiffness);
  out["modes"] = modes;
  out["resonance_risk"] = resonance_risk;
  out["advice"] = "set every arm joint's damping to " + std::to_string(c_critical) +
                  " N m s/rad to make the dominant sagittal mode critically damped" +
                  (resonance_risk ? "; a mode lies within 20 % of a gait harmonic, so an underdamped arm would resonate" : "");
  if (opt.json) {
    print_json(out);
  } else {
    std::cout << std::fixed << std::setprecision(3) << "payload " << cd.setup.payload_kg << " kg, step frequency "
              << opt.step_frequency_hz << " Hz\n  critical damping (dominant sagittal mode, zeta = 1): " << c_critical
              << " N m s/rad on every joint\n";
    for (const auto& m : modes) {
      std::cout << "  mode " << m["frequency_hz"].get<double>() << " Hz (" << m["direction"].get<std::string>() << "): nearest harmonic "
                << m["nearest_harmonic"].get<int>() << " x " << opt.step_frequency_hz << " Hz, "
                << 100.0 * m["relative_distance"].get<double>() << " % away\n";
    }
    std::cout << "  " << out["advice"].get<std::string>() << "\n";
  }
  return kExitOk;
}

}  // namespace

void register_analyze_bode(CLI::App& analyze, int& exit_code) {
  auto opt = std::make_shared<BodeOptions>();
  CLI::App* sub = analyze.add_subcommand("bode", "Bode magnitude and phase of G(s), paper eq. 10, over 0.1-100 Hz");
  add_arm_options(sub, opt->arm);
  sub->add_option("--regime", opt->arm.regime, "ud, cd, od, or all (from the arm config)")->each([opt](const std::string&) { opt->regime_given = true; });
  sub->add_option("--k", opt->k, "explicit equivalent stiffness, N/m");
  sub->add_option("--c", opt->c, "explicit equivalent damping, N s/m");
  sub->add_option("--z-load", opt->z_load, "explicit load height above ground, m");
  sub->add_option("--total-mass", opt->total_mass, "explicit robot + arm + load mass, kg");
  sub->add_option("--points", opt->points, "log-spaced frequency points")->capture_default_str();
  sub->add_option("--step-frequency", opt->step_frequency_hz, "gait step frequency, Hz: marks its first four harmonics");
  sub->add_option("--out", opt->out_dir, "write bode.png (gnuplot) and bode.csv here");
  sub->add_flag("--json", opt->json, "print one JSON document");
  sub->callback([opt, &exit_code] { exit_code = run_bode(*opt); });
}

void register_analyze_modes(CLI::App& analyze, int& exit_code) {
  auto opt = std::make_shared<ModesOptions>();
  CLI::App* sub = analyze.add_subcommand("modes", "Modal analysis of the loaded arm at its nominal configuration; exit 1 if the "
                                                  "configured regime disagrees with the damping ratio");
  add_arm_options(sub, opt->arm);
  sub->add_option("--regime", opt->arm.regime, "ud, cd or od (which dampers of the arm config)")->capture_default_str();
  sub->add_flag("--json", opt->json, "print one JSON document");
  sub->callback([opt, &exit_code] { exit_code = run_modes(*opt); });
}

void register_analyze_advise(CLI::App& analyze, int& exit_code) {
  auto opt = std::make_shared<AdviseOptions>();
  CLI::App* sub = analyze.add_subcommand("advise", "Joint damping that makes the loaded arm critically damped, and how far its modes "
                                                   "sit from the gait's harmonics");
  add_arm_options(sub, opt->arm);
  sub->add_option("--step-frequency", opt->step_frequency_hz, "gait step frequency, Hz");
  sub->add_option("--harmonics", opt->harmonics, "how many harmonics to compare")->capture_default_str();
  sub->add_flag("--json", opt->json, "print one JSON document");
  sub->callback([opt, &exit_code] { exit_code = run_advise(*opt); });
}

CLI::App* register_analyze_verbs(CLI::App& app, int& exit_code) {
  CLI::App* analyze = app.add_subcommand("analyze", "Stability analysis: zmp, bode, modes, advise");
  analyze->require_subcommand(1);
  register_analyze_zmp(*analyze, exit_code);
  register_analyze_bode(*analyze, exit_code);
  register_analyze_modes(*analyze, exit_code);
  register_analyze_advise(*analyze, exit_code);
  return analyze;
}

}  // namespace zimp::cli
