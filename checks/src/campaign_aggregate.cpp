// Aggregates of a campaign per group_by cell, and the margin violin figure.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "zimp/checks/campaign.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/figures.hpp"
#include "zimp/common/files.hpp"

namespace zimp::checks {
namespace {

// Metrics averaged over a cell's sessions (mean of per-session values; null ones skipped).
const std::vector<std::string> kMeanMetrics = {"violation_percent", "min_margin_m",  "mean_margin_m",
                                               "rms_pitch_deg",     "rms_roll_deg",  "grf_effort_n",
                                               "peak_grf_effort_n", "two_foot_support_percent", "observer_rms_error_n"};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

std::size_t axis_index(const CampaignFile& c, const std::string& name) {
  for (std::size_t a = 0; a < c.axes.size(); ++a) {
    if (c.axes[a].name == name) return a;
  }
  return 0;
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string fmt(const nlohmann::json& v, int precision = 3) {
  if (!v.is_number()) return v.is_boolean() ? (v.get<bool>() ? "yes" : "no") : (v.is_string() ? v.get<std::string>() : "-");
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << v.get<double>();
  return s.str();
}

struct Cell {
  std::vector<std::string> key;  // labels of the group_by axes
  std::vector<const RunOutcome*> runs;
};

std::vector<Cell> cells(const CampaignFile& c, const std::vector<RunOutcome>& outcomes) {
  std::vector<Cell> out;
  std::map<std::vector<std::string>, std::size_t> index;
  for (const RunOutcome& r : outcomes) {
    std::vector<std::string> key;
    for (const std::string& g : c.group_by) key.push_back(r.run.labels[axis_index(c, g)]);
    auto [it, inserted] = index.try_emplace(key, out.size());
    if (inserted) out.push_back({key, {}});
    out[it->second].runs.push_back(&r);
  }
  return out;
}

// A Gaussian kernel density of `v` on `n` points spanning its range (Silverman's bandwidth).
std::pair<std::vector<double>, std::vector<double>> density(const std::vector<double>& v, int n) {
  if (v.size() < 2) return {};
  double mean = 0, var = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  for (double x : v) var += (x - mean) * (x - mean);
  const double sd = std::sqrt(var / static_cast<double>(v.size() - 1));
  const double h = std::max(1.06 * sd * std::pow(static_cast<double>(v.size()), -0.2), 1e-4);
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  // Bin first (the margins of a session number tens of thousands), then smooth the bins.
  const int bins = 400;
  const double b0 = *lo - 3 * h, b1 = *hi + 3 * h, bw = (b1 - b0) / bins;
  std::vector<double> hist(bins, 0.0);
  for (double x : v) hist[static_cast<std::size_t>(std::clamp(static_cast<int>((x - b0) / bw), 0, bins - 1))] += 1.0;
  std::vector<double> ys, ds;
  for (int i = 0; i < n; ++i) {
    const double y = *lo + (*hi - *lo) * i / (n - 1);
    double d = 0;
    for (int b = 0; b < bins; ++b) {
      const double u = (y - (b0 + (b + 0.5) * bw)) / h;
      if (std::abs(u) < 5) d += hist[static_cast<std::size_t>(b)] * std::exp(-0.5 * u * u);
    }
    ys.push_back(y);
    ds.push_back(d / (static_cast<double>(v.size()) * h * std::sqrt(2 * M_PI)));
  }
  return {ys, ds};
}

void write_violin(const CampaignFile& c, const std::vector<RunOutcome>& outcomes, const std::string& out_dir, nlohmann::json& doc) {
  const std::size_t xa = axis_index(c, c.violin_x);
  std::vector<std::size_t> panel_axes;
  for (const std::string& p : c.violin_panels) panel_axes.push_back(axis_index(c, p));
  const std::size_t rows = panel_axes.size() >= 1 ? c.axes[panel_axes[0]].labels.size() : 1;
  const std::size_t cols = panel_axes.size() >= 2 ? c.axes[panel_axes[1]].labels.size() : 1;
  const std::vector<std::string>& xs = c.axes[xa].labels;

  std::ostringstream gp;
  gp << "set terminal pngcairo size " << 380 * cols + 80 << "," << 320 * rows + 60 << " enhanced font 'Sans,10'\n"
     << "set output '" << out_dir << "/violin.png'\nset datafile separator ','\n"
     << "set multiplot layout " << rows << "," << cols << " title 'ZMP margin per session tick (" << c.name << ")'\n"
     << "set grid ytics\nset style fill transparent solid 0.5\nunset key\nset ylabel 'margin (m)'\n";
  gp << "set xtics (";
  for (std::size_t i = 0; i < xs.size(); ++i) gp << (i ? ", " : "") << "'" << xs[i] << "' " << i + 1;
  gp << ")\nset xrange [0.4:" << static_cast<double>(xs.size()) + 0.6 << "]\n";
  nlohmann::json files = nlohmann::json::array();
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t col = 0; col < cols; ++col) {
      std::string title;
      if (!panel_axes.empty()) title += c.axes[panel_axes[0]].name + " " + c.axes[panel_axes[0]].labels[r];
      if (panel_axes.size() > 1) title += ", " + c.axes[panel_axes[1]].name + " " + c.axes[panel_axes[1]].labels[col];
      gp << "set title '" << title << "'\n";
      std::vector<std::string> plots, labels;
      for (std::size_t xi = 0; xi < xs.size(); ++xi) {
        std::vector<double> pooled;
        for (const RunOutcome& o : outcomes) {
          if (o.run.labels[xa] != xs[xi]) continue;
          if (!panel_axes.empty() && o.run.labels[panel_axes[0]] != c.axes[panel_axes[0]].labels[r]) continue;
          if (panel_axes.size() > 1 && o.run.labels[panel_axes[1]] != c.axes[panel_axes[1]].labels[col]) continue;
          pooled.insert(pooled.end(), o.margins.begin(), o.margins.end());
        }
        // Only the ticks on the axis shape the violin; the others are said on the panel.
        const auto off_axis = std::partition(pooled.begin(), pooled.end(), [&](double m) {
          return m >= c.violin_y_min && m <= c.violin_y_max;
        });
        const auto clipped = static_cast<std::size_t>(pooled.end() - off_axis);
        pooled.erase(off_axis, pooled.end());
        if (clipped > 0) {
          labels.push_back("set label " + std::to_string(10 + xi) + " '" + std::to_string(clipped) + " off axis' at " +
                           std::to_string(xi + 1) + ", graph 0.04 center font ',8'");
        }
        const auto [ys, ds] = density(pooled, 120);
        if (ys.empty()) continue;
        const double peak = *std::max_element(ds.begin(), ds.end());
        // Closed outline: up the right side, down the left; half-width 0.4 at the peak density.
        std::ostringstream csv;
        csv.precision(6);
        const double x0 = static_cast<double>(xi + 1);
        for (std::size_t i = 0; i < ys.size(); ++i) csv << x0 + 0.4 * ds[i] / peak << "," << ys[i] << "\n";
        for (std::size_t i = ys.size(); i-- > 0;) csv << x0 - 0.4 * ds[i] / peak << "," << ys[i] << "\n";
        const std::string file = out_dir + "/violin_" + std::to_string(r) + "_" + std::to_string(col) + "_" + std::to_string(xi) + ".csv";
        write_text_file(file, csv.str());
        files.push_back(file);
        plots.push_back("'" + file + "' using 1:2 with filledcurves closed lc " + std::to_string(xi + 1));
      }
      if (plots.empty()) gp << "set label 1 'no ticks in the window (every session fell first)' at graph 0.5, graph 0.5 center\n";
      for (const std::string& l : labels) gp << l << "\n";
      gp << "set yrange [" << c.violin_y_min << ":" << c.violin_y_max << "]\n";
      plots.push_back("0.04 with lines dt 2 lc rgb 'red'");
      gp << "plot ";
      for (std::size_t i = 0; i < plots.size(); ++i) gp << (i ? ", " : "") << plots[i];
      gp << "\nunset label\n";
    }
  }
  gp << "unset multiplot\n";
  write_text_file(out_dir + "/violin.gp", gp.str());
  run_gnuplot(out_dir + "/violin.gp", out_dir + "/violin.png");
  doc["violin"] = out_dir + "/violin.png";
}

}  // namespace

nlohmann::json write_campaign_aggregates(const CampaignFile& c, const std::vector<RunOutcome>& outcomes, const std::string& out_dir) {
  nlohmann::json rows = nlohmann::json::array();
  for (const Cell& cell : cells(c, outcomes)) {
    nlohmann::json row;
    for (std::size_t g = 0; g < c.group_by.size(); ++g) row[c.group_by[g]] = cell.key[g];
    int checked = 0, passed = 0, fell = 0;
    std::vector<double> pooled;
    std::map<std::string, std::pair<double, int>> sums;
    for (const RunOutcome* r : cell.runs) {
      if (!r->checked) continue;
      ++checked;
      passed += r->verdict.value("pass", false);
      fell += r->verdict["metrics"].value("fell", false);
      for (const std::string& m : kMeanMetrics) {
        const auto& v = r->verdict["metrics"][m];
        if (v.is_number()) {
          sums[m].first += v.get<double>();
          ++sums[m].second;
        }
      }
      pooled.insert(pooled.end(), r->margins.begin(), r->margins.end());
    }
    row["sessions"] = cell.runs.size();
    row["checked"] = checked;
    row["passed"] = passed;
    row["fell"] = fell;
    for (const std::string& m : kMeanMetrics) row[m] = sums.count(m) ? num(sums[m].first / sums[m].second) : nlohmann::json(nullptr);
    row["margin_p05_m"] = num(quantile(pooled, 0.05));
    row["margin_p50_m"] = num(quantile(pooled, 0.50));
    row["margin_p95_m"] = num(quantile(pooled, 0.95));
    row["margin_iqr_m"] = num(quantile(pooled, 0.75) - quantile(pooled, 0.25));
    rows.push_back(row);
  }
  nlohmann::json doc = {{"campaign", c.name}, {"group_by", c.group_by}, {"rows", rows}};
  int failed = 0;
  for (const RunOutcome& r : outcomes) failed += !r.checked;
  doc["sessions"] = outcomes.size();
  doc["failed_sessions"] = failed;

  // Tables: the same columns in Markdown and CSV.
  std::vector<std::string> cols = c.group_by;
  for (const char* k : {"sessions", "passed", "fell"}) cols.push_back(k);
  cols.insert(cols.end(), kMeanMetrics.begin(), kMeanMetrics.end());
  for (const char* k : {"margin_p05_m", "margin_p50_m", "margin_p95_m", "margin_iqr_m"}) cols.push_back(k);
  std::ostringstream md, csv;
  md << "| " ;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    md << cols[i] << " | ";
    csv << (i ? "," : "") << cols[i];
  }
  md << "\n|";
  for (std::size_t i = 0; i < cols.size(); ++i) md << "---|";
  md << "\n";
  csv << "\n";
  for (const auto& row : rows) {
    md << "| ";
    for (std::size_t i = 0; i < cols.size(); ++i) {
      const auto& v = row[cols[i]];
      const std::string text = v.is_number_integer() ? std::to_string(v.get<long>()) : fmt(v);
      md << text << " | ";
      csv << (i ? "," : "") << (v.is_null() ? "" : text);
    }
    md << "\n";
    csv << "\n";
  }
  write_text_file(out_dir + "/aggregate.md", md.str());
  write_text_file(out_dir + "/aggregate.csv", csv.str());
  if (!c.violin_x.empty()) write_violin(c, outcomes, out_dir, doc);
  write_text_file(out_dir + "/aggregate.json", doc.dump(2) + "\n");
  return doc;
}

}  // namespace zimp::checks
