#pragma once
// Whether n values are all finite: what the estimator and the supervisor ask of every input.
#include <cmath>

namespace zimp::deploy {

inline bool all_finite(const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace zimp::deploy
