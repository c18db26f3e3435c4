#pragma once
// `zimp check --report DIR`: an HTML page (no scripts, relative PNGs made with gnuplot) that
// opens offline: the verdict table and figures of the margin over time with the threshold and
// the disturbance events, the ZMP path inside the support polygons, pitch and roll, the
// commanded GRFs and the margin distribution.

#include <string>

#include "zimp/checks/log_check.hpp"

namespace zimp::checks {

// Writes DIR/index.html with its figures and data beside it; returns the page's path.
// Needs the result's series (LogCheckOptions::record_series). Throws InputError if gnuplot fails.
std::string write_report(const LogCheckResult& result, const std::string& log_path, const std::string& dir);

}  // namespace zimp::checks
