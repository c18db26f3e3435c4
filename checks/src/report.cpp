#include "zimp/checks/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "zimp/common/figures.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"

namespace zimp::checks {
namespace {

constexpr std::size_t kMaxPoints = 4000;  // per line in a figure: enough for the eye, quick for gnuplot

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string fmt(double v) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

std::string gp_header(const std::string& png, const std::string& title, const std::string& xl, const std::string& yl) {
  return "set terminal pngcairo size 1000,500 enhanced font 'Sans,11'\nset output '" + png +
         "'\nset datafile separator ','\nset grid\nset key top right\nset title '" + title + "'\nset xlabel '" + xl +
         "'\nset ylabel '" + yl + "'\n";
}

using Figures = std::vector<std::pair<std::string, std::string>>;  // PNG file name, caption

// Every k-th tick so that a figure has at most kMaxPoints.
std::vector<TickSample> thinned(const std::vector<TickSample>& ticks) {
  const std::size_t step = std::max<std::size_t>(1, ticks.size() / kMaxPoints);
  std::vector<TickSample> out;
  for (std::size_t i = 0; i < ticks.size(); i += step) out.push_back(ticks[i]);
  return out;
}

void line_figure(const std::string& dir, const std::string& stem, const std::string& title, const std::string& y_label,
                 const std::vector<Series>& series, const std::vector<double>& markers, const std::string& caption,
                 Figures& figures) {
  LinePlot p;
  p.title = title;
  p.x_label = "time (s)";
  p.y_label = y_label;
  p.series = series;
  p.vertical_markers = markers;
  write_line_plot(p, dir + "/" + stem);
  figures.push_back({stem + ".png", caption});
}

void zmp_path_figure(const SessionSeries& s, const std::vector<TickSample>& ticks, const std::string& dir, Figures& figures) {
  std::ostringstream polys, path;
  polys.precision(6);
  path.precision(6);
  const std::size_t step = std::max<std::size_t>(1, s.polygons.size() / 400);
  for (std::size_t i = 0; i < s.polygons.size(); i += step) {
    const auto& v = s.polygons[i].vertices;
    for (std::size_t k = 0; k <= v.size(); ++k) polys << v[k % v.size()].x() << "," << v[k % v.size()].y() << "\n";
    polys << "\n";
  }
  for (const TickSample& t : ticks) {
    if (t.zmp.allFinite()) path << t.zmp.x() << "," << t.zmp.y() << "\n";
  }
  write_text_file(dir + "/zmp_polygons.csv", polys.str());
  write_text_file(dir + "/zmp_path.csv", path.str());
  std::string gp = gp_header(dir + "/zmp_path.png", "ZMP path inside the support polygons", "world x (m)", "world y (m)");
  gp += "set size ratio -1\nset offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\nplot '" + dir + "/zmp_polygons.csv' using 1:2 with lines lc rgb '#b0b0b0' title 'support polygons', '" +
        dir + "/zmp_path.csv' using 1:2 with lines lw 2 lc rgb '#c03030' title 'ZMP'\n";
  write_text_file(dir + "/zmp_path.gp", gp);
  run_gnuplot(dir + "/zmp_path.gp", dir + "/zmp_path.png");
  figures.push_back({"zmp_path.png", "The recomputed ZMP (red) and the support polygons of the stance feet (grey, every 0.1 s and at each contact change)."});
}

void histogram_figure(const std::vector<TickSample>& ticks, double threshold, const std::string& dir, Figures& figures) {
  std::vector<double> m;
  for (const TickSample& t : ticks) {
    if (std::isfinite(t.margin)) m.push_back(t.margin);
  }
  if (m.empty()) return;
  const auto [lo_it, hi_it] = std::minmax_element(m.begin(), m.end());
  const double lo = *lo_it, hi = std::max(*hi_it, lo + 1e-3);
  const int bins = 60;
  const double width = (hi - lo) / bins;
  std::vector<double> centers(bins), counts(bins, 0.0);
  for (int b = 0; b < bins; ++b) centers[static_cast<std::size_t>(b)] = lo + (b + 0.5) * width;
  for (double v : m) counts[static_cast<std::size_t>(std::clamp(static_cast<int>((v - lo) / width), 0, bins - 1))] += 100.0 / static_cast<double>(m.size());
  write_text_file(dir + "/margin_hist.csv", to_csv({"margin_m", "percent_of_ticks"}, {centers, counts}));
  std::string gp = gp_header(dir + "/margin_hist.png", "Margin distribution", "margin (m)", "% of ticks");
  gp += "set style fill solid 0.6\nset arrow from " + std::to_string(threshold) + ", graph 0 to " + std::to_string(threshold) +
        ", graph 1 nohead dt 2 lw 2 lc rgb 'red'\nplot '" + dir + "/margin_hist.csv' every ::1 using 1:2:(" + std::to_string(width) +
        ") with boxes lc rgb '#3060c0' title 'margin'\n";
  write_text_file(dir + "/margin_hist.gp", gp);
  run_gnuplot(dir + "/margin_hist.gp", dir + "/margin_hist.png");
  figures.push_back({"margin_hist.png", "Distribution of the margin over the state ticks with support; red dashed: the violation threshold."});
}

// The end-effector against its reference (the paper's Fig. 6): each world axis over time, from
// the reference's first point, and the path in the y-z plane.
void end_effector_figures(const std::vector<TickSample>& ticks, const std::string& dir, Figures& figures) {
  const TickSample* first = nullptr;
  for (const TickSample& t : ticks) {
    if (t.ee_reference.allFinite()) {
      first = &t;
      break;
    }
  }
  if (first == nullptr) return;
  const Vec3 anchor = first->ee_reference;
  std::vector<Series> axes;
  for (int i = 0; i < 3; ++i) {
    const std::string name(1, "xyz"[i]);
    Series measured{name, {}, {}}, reference{name + " reference", {}, {}};
    for (const TickSample& t : ticks) {
      if (!t.ee_reference.allFinite()) continue;
      measured.x.push_back(t.t);
      measured.y.push_back(t.ee[i] - anchor[i]);
      reference.x.push_back(t.t);
      reference.y.push_back(t.ee_reference[i] - anchor[i]);
    }
    axes.push_back(measured);
    axes.push_back(reference);
  }
  line_figure(dir, "end_effector", "End-effector and its reference", "from the reference's start (m)", axes, {},
              "The end-effector (SIM_TRUTH, or the base and the arm's encoders) and ZIMP_TELEOP's reference, each world axis from the reference's first point.",
              figures);
  std::ostringstream path;
  path.precision(6);
  for (const TickSample& t : ticks) {
    if (t.ee_reference.allFinite()) path << t.ee.y() << "," << t.ee.z() << "," << t.ee_reference.y() << "," << t.ee_reference.z() << "\n";
  }
  write_text_file(dir + "/end_effector_path.csv", path.str());
  std::string gp = gp_header(dir + "/end_effector_path.png", "End-effector path, world y-z", "world y (m)", "world z (m)");
  gp += "set size ratio -1\nset offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\nplot '" + dir +
        "/end_effector_path.csv' using 3:4 with lines lw 3 lc rgb '#b0b0b0' title 'reference', '" + dir +
        "/end_effector_path.csv' using 1:2 with lines lw 1 lc rgb '#c03030' title 'end-effector'\n";
  write_text_file(dir + "/end_effector_path.gp", gp);
  run_gnuplot(dir + "/end_effector_path.gp", dir + "/end_effector_path.png");
  figures.push_back({"end_effector_path.png", "The end-effector's path in the world y-z plane (red) over its reference's (grey)."});
}

// The ARMPC's predicted arm joints against the measured ones: each plan's prediction
// kArmPredictionAhead_s ahead, drawn at the time it was for.
void arm_prediction_figure(const SessionSeries& s, const std::vector<TickSample>& ticks, const std::string& dir, Figures& figures) {
  if (s.arm_predictions.empty()) return;
  const char* names[] = {"yaw", "pitch", "elbow"};
  std::vector<Series> joints;
  for (int j = 0; j < 3; ++j) {
    Series measured{std::string(names[j]), {}, {}}, predicted{std::string(names[j]) + " predicted", {}, {}};
    for (const TickSample& t : ticks) {
      if (!std::isfinite(t.arm_q[j])) continue;
      measured.x.push_back(t.t);
      measured.y.push_back(t.arm_q[j]);
    }
    for (const ArmPrediction& p : s.arm_predictions) {
      predicted.x.push_back(p.t);
      predicted.y.push_back(p.q[j]);
    }
    joints.push_back(measured);
    joints.push_back(predicted);
  }
  line_figure(dir, "arm_prediction", "Arm joints: measured and the ARMPC's prediction " + fmt(kArmPredictionAhead_s) + " s ahead",
              "angle (rad)", joints, {},
              "ARM_STATE's joints and, for each ZIMP_PLAN, the ARMPC's predicted joints " + fmt(kArmPredictionAhead_s) +
                  " s after the plan, drawn at the time they were predicted for.",
              figures);
}

std::string page(const LogCheckResult& r, const std::string& log_path, const Figures& figures) {
  const Verdict& v = r.verdict;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>zimp check: " << html_escape(log_path)
    << "</title>\n<style>body{font-family:sans-serif;max-width:1060px;margin:1em auto;color:#222}"
       "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ccc;padding:2px 8px;text-align:left}"
       ".pass{color:#176f2c;font-weight:bold}.fail{color:#b00020;font-weight:bold}img{max-width:100%;border:1px solid #ddd}"
       "figure{margin:1em 0}</style></head><body>\n";
  h << "<h1>Session check: <span class=\"" << (v.pass ? "pass\">PASS" : "fail\">FAIL") << "</span></h1>\n";
  h << "<p>Log <code>" << html_escape(log_path) << "</code>; session <code>" << html_escape(r.session.session_id) << "</code>, scenario <code>"
    << html_escape(r.session.scenario) << "</code>, source " << html_escape(r.session.source) << "; " << r.stats.events << " events, "
    << r.stats.bytes << " bytes. ZMP of robot + arm + payload from " << html_escape(v.metrics.zmp_source) << ", f_ext from "
    << html_escape(v.metrics.force_source) << ".</p>\n";
  for (const std::string& w : v.warnings) h << "<p class=\"fail\">warning: " << html_escape(w) << "</p>\n";
  h << "<h2>Invariants</h2>\n<table><tr><th>invariant</th><th>value</th><th>threshold</th><th>result</th></tr>\n";
  for (const Invariant& i : v.invariants) {
    h << "<tr><td>" << html_escape(i.name) << "</td><td>" << fmt(i.value) << " " << html_escape(i.unit) << "</td><td>"
      << (i.upper_bound ? "&le; " : "&ge; ") << fmt(i.threshold) << "</td><td class=\"" << (i.pass ? "pass\">pass" : "fail\">FAIL")
      << "</td></tr>\n";
  }
  h << "</table>\n<h2>Metrics</h2>\n<table>\n";
  const Metrics& m = v.metrics;
  const std::vector<std::pair<std::string, std::string>> rows = {
      {"duration", fmt(m.duration_s) + " s"},
      {"state ticks (window)", std::to_string(m.state_ticks)},
      {"violations below " + fmt(r.thresholds.violation_margin_m) + " m", fmt(m.violation_percent) + " % (" + std::to_string(m.violation_ticks) + " ticks)"},
      {"minimum / mean margin", fmt(m.min_margin_m) + " / " + fmt(m.mean_margin_m) + " m"},
      {"two-foot support", fmt(m.two_foot_support_s) + " s (" + fmt(m.two_foot_support_percent) + " %)"},
      {"RMS pitch / roll", fmt(m.rms_pitch_deg) + " / " + fmt(m.rms_roll_deg) + " deg"},
      {"horizontal GRF effort", m.grf_effort_n ? fmt(*m.grf_effort_n) + " N" : "- (no plans)"},
      {"fell", m.fell ? "yes, at " + fmt(m.fall_time_s.value_or(NAN)) + " s" : "no"},
  };
  for (const auto& [k, val] : rows) h << "<tr><td>" << html_escape(k) << "</td><td>" << html_escape(val) << "</td></tr>\n";
  h << "</table>\n<h2>Figures</h2>\n";
  for (const auto& [file, caption] : figures) {
    h << "<figure><img src=\"" << file << "\" alt=\"" << html_escape(caption) << "\"><figcaption>" << html_escape(caption)
      << "</figcaption></figure>\n";
  }
  h << "</body></html>\n";
  return h.str();
}

}  // namespace

std::string write_report(const LogCheckResult& r, const std::string& log_path, const std::string& dir) {
  make_directories(dir);
  const std::vector<TickSample> ticks = thinned(r.series.ticks);
  Figures figures;
  Series margin{"margin", {}, {}}, pitch{"pitch", {}, {}}, roll{"roll", {}, {}}, effort{"horizontal effort sum |f_xy|", {}, {}};
  std::array<Series, kNumLegs> fz;
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) fz[leg].title = std::string(kLegNames[leg]) + " f_z";
  bool have_grf = false;
  for (const TickSample& t : ticks) {
    margin.x.push_back(t.t);
    margin.y.push_back(t.margin);
    pitch.x.push_back(t.t);
    pitch.y.push_back(t.pitch_deg);
    roll.x.push_back(t.t);
    roll.y.push_back(t.roll_deg);
    if (std::isfinite(t.grf_effort)) {
      have_grf = true;
      effort.x.push_back(t.t);
      effort.y.push_back(t.grf_effort);
      for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
        fz[leg].x.push_back(t.t);
        fz[leg].y.push_back(t.grf_z[leg]);
      }
    }
  }
  std::vector<double> events;
  for (const EventSample& e : r.series.events) {
    if (e.kind.find("disturbance") != std::string::npos) events.push_back(e.t);
  }
  if (!ticks.empty()) {
    const double thr = r.thresholds.violation_margin_m;
    const Series threshold{"threshold " + fmt(thr) + " m", {ticks.front().t, ticks.back().t}, {thr, thr}};
    line_figure(dir, "margin", "ZMP margin (dashed: disturbance events)", "margin (m)", {margin, threshold}, events,
                "Signed ZMP margin at every state tick (thinned to at most 4000 points); below the threshold is a violation; gaps are ticks without support.",
                figures);
    zmp_path_figure(r.series, ticks, dir, figures);
    line_figure(dir, "attitude", "Base pitch and roll", "angle (deg)", {pitch, roll}, events, "Base pitch and roll (Z-Y-X).", figures);
    if (have_grf) {
      std::vector<Series> grf(fz.begin(), fz.end());
      grf.push_back(effort);
      line_figure(dir, "grf", "Commanded ground reaction forces (plan node 0)", "force (N)", grf, events,
                  "The MPC's commanded forces (ZIMP_PLAN node 0, held between plans): normal force per foot and the horizontal effort.",
                  figures);
    }
    histogram_figure(r.series.ticks, thr, dir, figures);
    end_effector_figures(ticks, dir, figures);
    arm_prediction_figure(r.series, ticks, dir, figures);
  }
  const std::string index = dir + "/index.html";
  write_text_file(index, page(r, log_path, figures));
  return index;
}

}  // namespace zimp::checks
