#pragma once
// When the robot has fallen: one definition, from the robot config's `fall:` limits, for the
// plant (ends the session), the controller (goes to damping) and the checks (the verdict). Each
// measures the base's height above the ground its own way (the plant the true ground, the
// controller its stance-foot estimate, the checks the logged feet); the limits and the tilt are
// the same for all three.

#include "zimp/core/params.hpp"

namespace zimp {

// The angle of the base z axis from world z (0 upright, pi upside down), whatever the yaw.
double tilt_from_vertical(const Mat3& base_to_world);

// Below fall.min_base_height, or tilted beyond fall.max_tilt_rad.
bool has_fallen(const FallLimits& fall, double base_height_above_ground, double tilt_rad);

}  // namespace zimp
