// zimp analyze fft LOG [--step-frequency HZ] [--start S] [--out DIR] [--json]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "verbs_internal.hpp"
#include "zimp/checks/log_spectrum.hpp"
#include "zimp/common/figures.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"

namespace zimp::checks {
namespace {

struct FftOptions {
  std::string log;
  double step_frequency = 0.0;
  double start = -1.0;
  double max_frequency = 5.0;
  std::string out_dir;
  bool json = false;
};

nlohmann::json axis_json(const AxisSpectrum& a) {
  nlohmann::json h = nlohmann::json::array();
  for (const HarmonicMark& m : a.harmonics) h.push_back({{"order", m.order}, {"frequency_hz", m.frequency_hz}, {"magnitude", m.magnitude}});
  return {{"dominant_hz", a.dominant_hz}, {"rms_m_s2", a.rms}, {"harmonics", h}};
}

Series clipped(const std::string& title, const Spectrum& s, double fmax) {
  Series out{title, {}, {}};
  for (std::size_t i = 0; i < s.frequency_hz.size() && s.frequency_hz[i] <= fmax; ++i) {
    out.x.push_back(s.frequency_hz[i]);
    out.y.push_back(s.magnitude[i]);
  }
  return out;
}

int run_fft(const FftOptions& o) {
  LogSpectrumOptions lo;
  lo.log_path = o.log;
  if (o.step_frequency > 0) lo.step_frequency_hz = o.step_frequency;
  if (o.start >= 0) lo.start_s = o.start;
  const LogSpectrum s = log_spectrum(lo);

  nlohmann::json doc = {{"log", o.log},
                        {"source", s.source},
                        {"gait", s.gait},
                        {"step_frequency_hz", s.step_frequency_hz},
                        {"sample_rate_hz", s.sample_rate_hz},
                        {"start_s", s.start_s},
                        {"samples", s.samples},
                        {"x", axis_json(s.x)},
                        {"y", axis_json(s.y)}};
  if (!o.out_dir.empty()) {
    make_directories(o.out_dir);
    LinePlot plot;
    std::string gait = s.gait, source = s.source;  // gnuplot's enhanced text reads '_' as a subscript
    std::replace(gait.begin(), gait.end(), '_', ' ');
    std::replace(source.begin(), source.end(), '_', ' ');
    plot.title = "Horizontal base acceleration (" + gait + ", " + source + ")";
    plot.x_label = "frequency (Hz)";
    plot.y_label = "amplitude (m/s^2)";
    plot.series = {clipped("x (sagittal)", s.x.spectrum, o.max_frequency), clipped("y (lateral)", s.y.spectrum, o.max_frequency)};
    for (const HarmonicMark& m : s.x.harmonics) {
      if (m.frequency_hz <= o.max_frequency) plot.vertical_markers.push_back(m.frequency_hz);
    }
    write_line_plot(plot, o.out_dir + "/fft");
    doc["figure"] = o.out_dir + "/fft.png";
  }
  if (o.json) {
    print_json(doc);
    return kExitOk;
  }
  std::cout << std::setprecision(4) << "horizontal base acceleration from " << s.source << ", " << s.samples << " samples at "
            << s.sample_rate_hz << " Hz from " << s.start_s << " s; gait " << s.gait << " at " << s.step_frequency_hz << " Hz\n";
  for (const auto& [name, a] : {std::pair{"x", &s.x}, std::pair{"y", &s.y}}) {
    std::cout << name << ": rms " << a->rms << " m/s^2, dominant " << a->dominant_hz << " Hz; harmonics";
    for (const HarmonicMark& m : a->harmonics) std::cout << "  " << m.order << "f=" << m.frequency_hz << " Hz: " << m.magnitude;
    std::cout << "\n";
  }
  if (!o.out_dir.empty()) std::cout << "figure: " << o.out_dir << "/fft.png\n";
  return kExitOk;
}

}  // namespace

void register_analyze_fft(CLI::App& analyze, int& exit_code) {
  auto o = std::make_shared<FftOptions>();
  CLI::App* sub = analyze.add_subcommand("fft", "spectra of the horizontal base acceleration in a log, gait harmonics marked");
  sub->add_option("log", o->log, "session log (.lcmlog)")->required();
  sub->add_option("--step-frequency", o->step_frequency, "gait step frequency, Hz (default: the log's walking ZIMP_GAIT)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--start", o->start, "ignore the first S seconds (default: until the first walking ZIMP_GAIT)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--max-frequency", o->max_frequency, "upper end of the figure, Hz")->check(CLI::PositiveNumber);
  sub->add_option("--out", o->out_dir, "write fft.png, fft.csv and fft.gp into this folder");
  sub->add_flag("--json", o->json, "print one JSON document");
  sub->callback([o, &exit_code] { exit_code = run_fft(*o); });
}

}  // namespace zimp::checks
