#pragma once
// The bridge loop's timing: each tick's period against the nominal one, and overruns (a tick
// whose work ended after the next tick's deadline). What zimp-bridge publishes and prints.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace zimp::deploy {

struct LoopTimingSummary {
  int64_t ticks = 0;
  int64_t overruns = 0;
  double jitter_p50_us = 0, jitter_p99_us = 0, jitter_max_us = 0;  // |period - nominal|
};

class LoopTiming {
 public:
  explicit LoopTiming(double nominal_period_us) : nominal_us_(nominal_period_us) {}
  void period(double period_us) { jitter_us_.push_back(std::abs(period_us - nominal_us_)); }
  void overrun() { ++overruns_; }
  LoopTimingSummary summary() const {
    LoopTimingSummary s;
    s.ticks = static_cast<int64_t>(jitter_us_.size());
    s.overruns = overruns_;
    if (jitter_us_.empty()) return s;
    std::vector<double> v = jitter_us_;
    std::sort(v.begin(), v.end());
    const auto at = [&](double q) { return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]; };
    s.jitter_p50_us = at(0.5);
    s.jitter_p99_us = at(0.99);
    s.jitter_max_us = v.back();
    return s;
  }

 private:
  double nominal_us_;
  std::vector<double> jitter_us_;
  int64_t overruns_ = 0;
};

}  // namespace zimp::deploy
