#include "zimp/checks/log_spectrum.hpp"

#include <cmath>

#include "zimp/channels.hpp"
#include "zimp/checks/log_events.hpp"
#include "zimp/safe_decode.hpp"
#include "zimp/checks/system_model.hpp"
#include "zimp/common/error.hpp"

namespace zimp::checks {
namespace {

AxisSpectrum analyse_axis(const std::vector<double>& a, double rate, double fundamental, int count, double tol) {
  AxisSpectrum s;
  s.spectrum = magnitude_spectrum(a, rate);
  s.harmonics = mark_harmonics(s.spectrum, fundamental, count, tol);
  double best = -1.0;
  for (std::size_t i = 0; i < s.spectrum.frequency_hz.size(); ++i) {
    if (s.spectrum.frequency_hz[i] > 0.2 && s.spectrum.magnitude[i] > best) {
      best = s.spectrum.magnitude[i];
      s.dominant_hz = s.spectrum.frequency_hz[i];
    }
  }
  double mean = 0.0, sq = 0.0;
  for (double v : a) mean += v;
  mean /= static_cast<double>(a.size());
  for (double v : a) sq += (v - mean) * (v - mean);
  s.rms = std::sqrt(sq / static_cast<double>(a.size()));
  return s;
}

}  // namespace

LogSpectrum log_spectrum(const LogSpectrumOptions& o) {
  struct Sample {
    int64_t utime;
    Vec2 acc;
  };
  std::vector<Sample> imu, truth;
  std::optional<int64_t> walk_start;
  std::string gait;
  double gait_frequency = 0.0;
  aliengo_state_t state;
  sim_truth_t t;
  gait_t g;
  for_each_log_event(o.log_path, [&](const RawEvent& e) {
    if (e.channel == channel::kAliengoState && safe_decode(e.data, static_cast<std::size_t>(e.size), state)) {
      imu.push_back({state.utime, base_state(state).acceleration_from_imu.head<2>()});
    } else if (e.channel == channel::kSimTruth && safe_decode(e.data, static_cast<std::size_t>(e.size), t)) {
      truth.push_back({t.utime, Vec2(t.base_acceleration[0], t.base_acceleration[1])});
    } else if (e.channel == channel::kGait && safe_decode(e.data, static_cast<std::size_t>(e.size), g) && g.gait != "stand" &&
               g.step_frequency_hz > 0) {
      if (!walk_start) walk_start = g.utime;
      gait = g.gait;
      gait_frequency = g.step_frequency_hz;
    }
    return true;
  });
  if (imu.empty()) throw InputError(o.log_path + ": channel ALIENGO_STATE: no messages");

  LogSpectrum out;
  out.gait = gait.empty() ? "unknown" : gait;
  out.step_frequency_hz = o.step_frequency_hz.value_or(gait_frequency);
  if (!(out.step_frequency_hz > 0)) {
    throw InputError(o.log_path + ": channel ZIMP_GAIT: no walking gait in the log (give --step-frequency)");
  }
  const std::vector<Sample>& use = truth.size() * 2 >= imu.size() ? truth : imu;
  out.source = &use == &truth ? "sim_truth" : "imu";
  const int64_t first = imu.front().utime;
  out.start_s = o.start_s.value_or(walk_start ? static_cast<double>(*walk_start - first) * 1e-6 : 0.0);
  std::vector<double> ax, ay;
  int64_t t0 = 0, t1 = 0;
  for (const Sample& s : use) {
    if (static_cast<double>(s.utime - first) * 1e-6 < out.start_s) continue;
    if (ax.empty()) t0 = s.utime;
    t1 = s.utime;
    ax.push_back(s.acc.x());
    ay.push_back(s.acc.y());
  }
  if (ax.size() < 16 || t1 <= t0) {
    throw InputError(o.log_path + ": too few samples after " + std::to_string(out.start_s) + " s for a spectrum");
  }
  out.samples = ax.size();
  out.sample_rate_hz = static_cast<double>(ax.size() - 1) / (static_cast<double>(t1 - t0) * 1e-6);
  out.x = analyse_axis(ax, out.sample_rate_hz, out.step_frequency_hz, o.harmonics, o.tolerance_hz);
  out.y = analyse_axis(ay, out.sample_rate_hz, out.step_frequency_hz, o.harmonics, o.tolerance_hz);
  return out;
}

}  // namespace zimp::checks
