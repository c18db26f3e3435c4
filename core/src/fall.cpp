#include "zimp/core/fall.hpp"

#include <algorithm>
#include <cmath>

namespace zimp {

double tilt_from_vertical(const Mat3& base_to_world) { return std::acos(std::clamp(base_to_world(2, 2), -1.0, 1.0)); }

bool has_fallen(const FallLimits& fall, double base_height_above_ground, double tilt_rad) {
  return base_height_above_ground < fall.min_base_height || tilt_rad > fall.max_tilt_rad;
}

}  // namespace zimp
