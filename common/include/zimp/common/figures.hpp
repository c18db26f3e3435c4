#pragma once
// Figures through gnuplot: the data goes to CSV beside the figure, the script to a .gp file, so
// a figure can be regenerated or restyled by hand.

#include <string>
#include <vector>

namespace zimp {

struct Series {
  std::string title;
  std::vector<double> x;
  std::vector<double> y;
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_x = false;
  bool log_y = false;
  std::vector<Series> series;
  std::vector<double> vertical_markers;  // x positions of dashed vertical lines
};

// Writes OUT_STEM.csv (one x column per series), OUT_STEM.gp and OUT_STEM.png.
// Throws InputError when gnuplot is missing or fails.
void write_line_plot(const LinePlot& plot, const std::string& out_stem);

// The one gnuplot runner: runs SCRIPT (a .gp file that writes `figure`), its stderr in
// SCRIPT.log, removed when it succeeds. InputError "FIGURE: gnuplot failed or is missing (see
// SCRIPT.log; ...)" otherwise.
void run_gnuplot(const std::string& script_path, const std::string& figure);

// CSV of columns with a header row.
std::string to_csv(const std::vector<std::string>& header, const std::vector<std::vector<double>>& columns);

}  // namespace zimp
