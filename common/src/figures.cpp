#include "zimp/common/figures.hpp"

#include <cstdio>
#include <sstream>

#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/process.hpp"

namespace zimp {

std::string to_csv(const std::vector<std::string>& header, const std::vector<std::vector<double>>& columns) {
  std::ostringstream out;
  out.precision(10);
  for (std::size_t c = 0; c < header.size(); ++c) out << (c ? "," : "") << header[c];
  out << "\n";
  std::size_t rows = 0;
  for (const auto& col : columns) rows = std::max(rows, col.size());
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c) out << ",";
      if (r < columns[c].size()) out << columns[c][r];
    }
    out << "\n";
  }
  return out.str();
}

namespace {

// A gnuplot single-quoted string: a quote inside is doubled ("the ARMPC's" would end it).
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace

void write_line_plot(const LinePlot& plot, const std::string& out_stem) {
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;
  for (const Series& s : plot.series) {
    header.push_back("x_" + std::to_string(header.size() / 2));
    header.push_back(s.title);
    columns.push_back(s.x);
    columns.push_back(s.y);
  }
  write_text_file(out_stem + ".csv", to_csv(header, columns));

  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000,600 enhanced font 'Sans,11'\n"
     << "set output '" << out_stem << ".png'\n"
     << "set datafile separator ','\n"
     << "set key top right\nset grid\n"
     << "set title " << quoted(plot.title) << "\n"
     << "set xlabel " << quoted(plot.x_label) << "\nset ylabel " << quoted(plot.y_label) << "\n";
  if (plot.log_x) gp << "set logscale x\n";
  if (plot.log_y) gp << "set logscale y\n";
  for (double x : plot.vertical_markers) gp << "set arrow from " << x << ", graph 0 to " << x << ", graph 1 nohead dt 2 lc rgb 'gray40'\n";
  gp << "plot ";
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    gp << (i ? ", " : "") << "'" << out_stem << ".csv' using " << 2 * i + 1 << ":" << 2 * i + 2 << " with lines lw 2 title "
       << quoted(plot.series[i].title);
  }
  gp << "\n";
  write_text_file(out_stem + ".gp", gp.str());
  run_gnuplot(out_stem + ".gp", out_stem + ".png");
}

void run_gnuplot(const std::string& script_path, const std::string& figure) {
  const std::string log = script_path + ".log";
  std::optional<ExitStatus> status;
  try {
    Process gnuplot = Process::start({"gnuplot", {"gnuplot", script_path}, "/dev/null", log});
    status = gnuplot.wait();
  } catch (const InputError&) {  // not installed
  }
  if (!status || !status->ok()) {
    throw InputError(figure + ": gnuplot failed or is missing (see " + log + "; scripts/bootstrap installs it)");
  }
  std::remove(log.c_str());
}

}  // namespace zimp
