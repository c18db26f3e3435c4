#include "zimp/sim/ee_reference.hpp"

#include <algorithm>
#include <cmath>

namespace zimp::sim {
namespace {

int axis_index(const ConfigReader& r, const std::string& key, char c) {
  switch (c) {
    case 'x': return 0;
    case 'y': return 1;
    case 'z': return 2;
    default: r.fail(key, std::string("unknown axis '") + c + "' (expected x, y or z)");
  }
}

}  // namespace

EeReferenceSpec parse_ee_reference(const ConfigReader& r) {
  EeReferenceSpec s;
  s.start_s = r.non_negative("start");
  const std::string type = r.text("type");
  if (type == "sine") {
    s.type = EeReferenceType::Sine;
    const std::string axis = r.text("axis");
    if (axis.size() != 1) r.fail("axis", "expected x, y or z, got '" + axis + "'");
    s.axis = axis_index(r, "axis", axis[0]);
    s.amplitude = r.positive("amplitude");
    s.frequency_hz = r.positive("frequency");
  } else if (type == "circle") {
    s.type = EeReferenceType::Circle;
    const std::string plane = r.text("plane");
    if (plane.size() != 2) r.fail("plane", "expected two axes (xy, yz, xz, ...), got '" + plane + "'");
    s.plane = {axis_index(r, "plane", plane[0]), axis_index(r, "plane", plane[1])};
    if (s.plane[0] == s.plane[1]) r.fail("plane", "the two axes must differ");
    s.radius = r.positive("radius");
    s.frequency_hz = r.positive("frequency");
  } else if (type == "targets") {
    s.type = EeReferenceType::Targets;
    const std::vector<double> v = r.numbers("points");
    if (v.empty() || v.size() % 3 != 0) r.fail("points", "expected offsets as [dx, dy, dz, ...], three numbers a point");
    for (std::size_t i = 0; i < v.size(); i += 3) s.points.emplace_back(v[i], v[i + 1], v[i + 2]);
    s.hold_s = r.positive("hold_s");
  } else {
    r.fail("type", "unknown end-effector reference '" + type + "' (expected sine, circle or targets)");
  }
  return s;
}

EeReferencePoint ee_reference_at(const EeReferenceSpec& s, double t) {
  const double tau = std::max(0.0, t - s.start_s);
  const double w = 2.0 * M_PI * s.frequency_hz;
  EeReferencePoint p;
  switch (s.type) {
    case EeReferenceType::Sine:
      p.offset[s.axis] = s.amplitude * std::sin(w * tau);
      p.velocity[s.axis] = s.amplitude * w * std::cos(w * tau);
      break;
    case EeReferenceType::Circle: {
      // About the anchor, (r sin wt, -r cos wt) in the plane's axes; the radius r grows linearly
      // over the first period (no jump away from the anchor), then stays R.
      const double period = 1.0 / s.frequency_hz;
      const double grow = tau < period ? tau / period : 1.0;
      const double rate = tau < period ? s.radius / period : 0.0;
      const double r = s.radius * grow;
      const int a = s.plane[0], b = s.plane[1];
      p.offset[a] = r * std::sin(w * tau);
      p.offset[b] = -r * std::cos(w * tau);
      p.velocity[a] = r * w * std::cos(w * tau) + rate * std::sin(w * tau);
      p.velocity[b] = r * w * std::sin(w * tau) - rate * std::cos(w * tau);
      break;
    }
    case EeReferenceType::Targets: {
      const auto i = std::min(static_cast<std::size_t>(tau / s.hold_s), s.points.size() - 1);
      p.offset = s.points[i];
      break;
    }
  }
  return p;
}

}  // namespace zimp::sim
