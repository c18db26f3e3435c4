// `zimp replay --report DIR`: one page around the first divergence (replay.hpp).
#include <cctype>
#include <filesystem>
#include <fstream>

#include "zimp/common/figures.hpp"
#include "zimp/common/files.hpp"
#include "zimp/replay/replay.hpp"

namespace zimp::replay {
namespace {

constexpr std::int64_t kBeforeUs = 500000, kAfterUs = 2000000;

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

std::string file_stem(const std::string& field) {
  std::string s;
  for (char c : field) s += std::isalnum(static_cast<unsigned char>(c)) != 0 ? c : '_';
  return s;
}

Series series(const std::string& title, const std::vector<std::pair<std::int64_t, double>>& points) {
  Series s{title, {}, {}};
  for (const auto& [t, v] : points) {
    s.x.push_back(1e-6 * static_cast<double>(t));
    s.y.push_back(v);
  }
  return s;
}

}  // namespace

void write_report(const ReplayResult& r, const std::string& dir) {
  make_directories(dir);
  std::string page = "<!doctype html><meta charset=utf-8><title>zimp replay</title>\n<h1>" + html_escape(r.log) +
                     " through " + html_escape(r.node) + "</h1>\n";
  const Comparison& c = r.comparison;
  if (!c.first) {
    page += "<p>Identical: " + std::to_string(c.compared) + " messages.</p>\n";
    write_text_file(dir + "/index.html", page);
    return;
  }
  const Divergence& d = *c.first;
  page += "<p>" + std::to_string(c.differences) + " of " + std::to_string(c.compared) +
          " messages differ. First divergence: utime " + std::to_string(d.utime) + ", " + html_escape(d.channel) + " seq " +
          std::to_string(d.seq) + ", <b>" + html_escape(d.field) + "</b>: recorded " + html_escape(d.recorded) +
          ", replayed " + html_escape(d.replayed) + ".</p>\n<table border=1><tr><th>field<th>messages<th>max abs<th>max rel\n";
  for (const FieldSummary& f : c.fields) {
    page += "<tr><td>" + html_escape(f.field) + "<td>" + std::to_string(f.messages) + "<td>" + std::to_string(f.max_abs) +
            "<td>" + std::to_string(f.max_rel) + "\n";
  }
  page += "</table>\n";
  std::size_t figures = 0;
  for (const FieldSummary& f : c.fields) {
    if (figures == kReportFields || f.first_column.empty()) continue;
    const std::string channel = f.field.substr(0, f.field.find('.'));
    const auto rec = field_over_time(r.recorded, channel, f.first_column, d.utime - kBeforeUs, d.utime + kAfterUs);
    const auto rep = field_over_time(r.replayed, channel, f.first_column, d.utime - kBeforeUs, d.utime + kAfterUs);
    if (rec.empty() && rep.empty()) continue;
    LinePlot plot;
    plot.title = channel + "." + f.first_column;
    plot.x_label = "utime, s";
    plot.y_label = f.first_column;
    plot.series = {series("recorded", rec), series("replayed", rep)};
    plot.vertical_markers = {1e-6 * static_cast<double>(d.utime)};
    const std::string stem = file_stem(plot.title);
    write_line_plot(plot, dir + "/" + stem);
    page += "<h2>" + html_escape(plot.title) + "</h2><img src=\"" + stem + ".png\">\n";
    ++figures;
  }
  write_text_file(dir + "/index.html", page);
}

}  // namespace zimp::replay
