#include "zimp/sim/tf_validation.hpp"

#include <cmath>
#include <complex>

#include "zimp/core/arm_analysis.hpp"
#include "zimp/sim/disturbance.hpp"
#include "zimp/sim/plant.hpp"
#include "zimp/sim/standing_pd.hpp"

namespace zimp::sim {
namespace {

// Fourier coefficient of a sampled signal at one frequency (a single-bin DFT: the comparison
// frequencies are log-spaced, which an FFT's linear bins do not give).
std::complex<double> dft_at(const std::vector<double>& x, double dt, double f) {
  std::complex<double> sum = 0.0;
  const std::complex<double> step = std::polar(1.0, -2.0 * M_PI * f * dt);
  std::complex<double> w = 1.0;
  for (double v : x) {
    sum += v * w;
    w *= step;
  }
  return sum * dt;
}

}  // namespace

double magnitude_agreement_percent(double sim, double model) {
  if (!(model > 0.0)) return 0.0;
  return 100.0 * std::max(0.0, 1.0 - std::abs(sim - model) / model);
}

double fit_percent(const std::vector<double>& y, const std::vector<double>& ref) {
  double mean = 0.0;
  for (double r : ref) mean += r;
  mean /= static_cast<double>(ref.size());
  double err = 0.0, spread = 0.0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    err += (y[i] - ref[i]) * (y[i] - ref[i]);
    spread += (ref[i] - mean) * (ref[i] - mean);
  }
  return spread > 0.0 ? 100.0 * (1.0 - std::sqrt(err / spread)) : 0.0;
}

TfValidation validate_transfer_function(const RobotParams& robot, const ArmParams& arm, const TfValidationOptions& o) {
  PlantConfig config;
  config.robot = robot;
  config.arm = arm;
  config.arm_setup = make_arm_setup(arm, o.payload_kg, o.regime);
  config.fixed_base = true;
  config.timestep = o.timestep;
  config.substeps = 1;
  const Plant plant(config);
  PlantState state = make_state(plant);
  const JointCommand stand = standing_pd_command(plant);

  Disturbance chirp;
  chirp.type = DisturbanceType::Chirp;
  chirp.amplitude = o.amplitude;
  chirp.f_start = o.f_start;
  chirp.f_end = o.f_end;
  chirp.duration = o.sweep_seconds;

  // The ZMP of the held trunk's support wrench on z = 0: where its moment has no horizontal part.
  auto zmp_x = [&] {
    const Wrench w = base_support_wrench(plant, state);
    return -w.torque.y() / w.force.z();
  };
  const double rest = zmp_x();
  const double dt = plant.tick_seconds();
  const int samples = static_cast<int>((o.sweep_seconds + o.tail_seconds) / dt);
  std::vector<double> force(static_cast<std::size_t>(samples)), zmp(static_cast<std::size_t>(samples));
  for (int k = 0; k < samples; ++k) {
    const Vec3 f = disturbance_force(chirp, state.time());
    step_tick(plant, state, stand, f);
    // The force applied over the tick and the ZMP at its end: a half-step lag, negligible at
    // these frequencies against the 0.5 ms step.
    force[static_cast<std::size_t>(k)] = f.x();
    zmp[static_cast<std::size_t>(k)] = zmp_x() - rest;
  }

  TfValidation out;
  const ArmAnalysis analysis = analyze_arm(robot, arm, config.arm_setup);
  out.model = analysis.reduced;
  // G(s) with the load height the simulated robot has (its standing base height puts the feet on
  // the ground, 1 cm lower than the config's nominal 0.35 m).
  out.model.load_height = ee_position(plant, make_state(plant)).z();
  out.frequency_hz = log_space(o.f_start, o.f_end, o.points);
  const BodeResponse g = bode(out.model, out.frequency_hz);
  out.model_magnitude = g.magnitude;
  for (std::size_t i = 0; i < out.frequency_hz.size(); ++i) {
    const double f = out.frequency_hz[i];
    const double h = std::abs(dft_at(zmp, dt, f) / dft_at(force, dt, f));
    out.sim_magnitude.push_back(h);
    out.point_agreement.push_back(magnitude_agreement_percent(h, out.model_magnitude[i]));
  }
  const double decades = std::log10(o.f_end / o.f_start);
  double total = 0.0;
  for (int b = 0; b < o.bands; ++b) {
    TfBand band;
    band.f_low = o.f_start * std::pow(10.0, decades * b / o.bands);
    band.f_high = o.f_start * std::pow(10.0, decades * (b + 1) / o.bands);
    int n = 0;
    for (std::size_t i = 0; i < out.frequency_hz.size(); ++i) {
      const double f = out.frequency_hz[i];
      const bool last = b + 1 == o.bands;
      if (f < band.f_low * (1 - 1e-12) || (last ? f > band.f_high * (1 + 1e-12) : f >= band.f_high)) continue;
      band.sim_gain_db += 20.0 * std::log10(out.sim_magnitude[i]);
      band.model_gain_db += 20.0 * std::log10(out.model_magnitude[i]);
      band.agreement_percent += out.point_agreement[i];
      ++n;
    }
    if (n > 0) {
      band.sim_gain_db /= n;
      band.model_gain_db /= n;
      band.agreement_percent /= n;
    }
    out.bands.push_back(band);
  }
  for (double m : out.point_agreement) total += m;
  out.agreement_percent = total / static_cast<double>(out.point_agreement.size());
  std::vector<double> sim_db, model_db;
  for (std::size_t i = 0; i < out.frequency_hz.size(); ++i) {
    sim_db.push_back(20.0 * std::log10(out.sim_magnitude[i]));
    model_db.push_back(20.0 * std::log10(out.model_magnitude[i]));
  }
  out.match_percent = fit_percent(sim_db, model_db);
  return out;
}

}  // namespace zimp::sim
