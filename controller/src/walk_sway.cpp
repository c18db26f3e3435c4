#include "walk_sway.hpp"

#include <algorithm>
#include <cmath>

namespace zimp::controller {
namespace {

constexpr double kTimeEps = 1e-6;  // s: utime rounding
// Passes of into_polygons over the edges: each pushes the point back inside the edges it
// violates; a few are enough for the two overlapping triangles of a crawl.
constexpr int kPolygonPasses = 6;
constexpr double kSharedVertexTolerance = 1e-9;  // m: the same foot in two supports
constexpr double kMinNormalForce = 1.0;          // N: below, the moment balance has no meaning

std::size_t idx(int leg) { return static_cast<std::size_t>(leg); }

int count(const Contacts& c) { return static_cast<int>(std::count(c.begin(), c.end(), true)); }

// Moves p into the intersection of the polygons, each shrunk by `inset` (approximately: a few
// passes pushing it along the inward normals of the edges it violates). A segment or a point
// (fewer than three feet): the nearest point of it.
Vec2 into_polygons(const std::vector<SupportPolygon>& polys, Vec2 p, double inset) {
  for (const SupportPolygon& poly : polys) {
    const auto& v = poly.vertices;
    if (v.size() == 1) return v[0];
    if (v.size() == 2) {
      const Vec2 d = v[1] - v[0];
      const double len = d.norm();
      const double s = std::clamp((p - v[0]).dot(d) / (len * len), std::min(0.5, inset / len), std::max(0.5, 1 - inset / len));
      return v[0] + s * d;
    }
  }
  for (int pass = 0; pass < kPolygonPasses; ++pass) {
    for (const SupportPolygon& poly : polys) {
      const auto& v = poly.vertices;
      for (std::size_t j = 0; j < v.size(); ++j) {
        const Vec2 e = (v[(j + 1) % v.size()] - v[j]).normalized();
        const Vec2 n(-e.y(), e.x());
        const double depth = n.dot(p - v[j]) - inset;
        if (depth < 0) p -= depth * n;
      }
    }
  }
  return p;
}

}  // namespace

// The feet down now and throughout the next sway_lead_s, so the body moves over the coming
// support before a lift-off. When that is a segment whose three-foot supports before and after
// both lie on one side of it (a two-leg phase of duty 0.7 with both legs of one side, or of one
// end, in the air), both of those supports instead: they overlap in a triangle on that side,
// which keeps the margin, and sway_target decides how far toward the segment to aim. A diagonal
// segment (the supports on opposite sides: no overlap) is kept as it is: it runs under the body.
double sway_lead(const ControllerParams& p, const Vec3& velocity_target) {
  const bool turning_in_place = velocity_target.z() != 0.0 && velocity_target.head<2>().isZero();
  return turning_in_place ? p.mpc.sway_lead_turn_s : p.mpc.sway_lead_s;
}

std::vector<Contacts> sway_supports(const ControllerParams& p, const GaitClock& clock, const Feet& feet,
                                    const Contacts& now, double t, double lead_s) {
  const double dt = p.mpc.dt;
  const double cycle = 1.0 / p.gait.step_frequency_hz;
  const double half_cycle = 0.5 / p.gait.step_frequency_hz;
  Contacts staying = now;
  for (double ahead = dt; ahead <= lead_s + kTimeEps; ahead += dt) {
    const Contacts later = contacts_at(p.gait, clock, t + ahead);
    for (int i = 0; i < kNumLegs; ++i) staying[idx(i)] = staying[idx(i)] && later[idx(i)];
  }
  if (count(staying) != 2) return {staying};
  // The three-foot support before the segment (looked for over half a cycle back) and after it
  // (over the next cycle).
  Contacts before = now;
  for (double back = dt; count(before) < 3 && back < half_cycle; back += dt) {
    before = contacts_at(p.gait, clock, t - back);
  }
  Contacts after{};
  bool past_segment = count(now) < 3;
  for (double ahead = dt; ahead < cycle; ahead += dt) {
    const Contacts later = contacts_at(p.gait, clock, t + ahead);
    if (count(later) < 3) {
      past_segment = true;
    } else if (past_segment) {
      after = later;
      break;
    }
  }
  if (count(before) != 3 || count(after) != 3) return {staying};
  // Which side of the segment a three-foot support's third foot is on.
  std::vector<Vec2> ends;
  for (int i = 0; i < kNumLegs; ++i) {
    if (staying[idx(i)]) ends.push_back(feet[idx(i)].head<2>());
  }
  const auto side = [&](const Contacts& c) {
    for (int i = 0; i < kNumLegs; ++i) {
      if (c[idx(i)] && !staying[idx(i)]) {
        const Vec2 e = ends[1] - ends[0], r = feet[idx(i)].head<2>() - ends[0];
        return e.x() * r.y() - e.y() * r.x();
      }
    }
    return 0.0;
  };
  if (side(before) * side(after) <= 0) return {staying};
  return {before, after};
}

// The static ZMP sits zmp_margin + sway_extra_inset inside the supports (their overlap when
// there are two), aimed sway_centering of the way toward their centroid (load sharing). Around a
// two-leg segment the aim is the segment's middle while that is within max_sway_onto_segment of
// the static ZMP (a side segment: the body sways over the two feet that stay down), else the
// supports' centroid: with the payload's forward offset (0.36 m from the rear pair's middle with
// 5 kg in the circular crawl) aiming at the rear pair ran the body back out of the front foot's
// reach, and the MPC bridges the 0.1 s two-leg phase instead.
Vec2 sway_target(const ControllerParams& p, const std::vector<SupportPolygon>& polys, const Vec2& static_cop) {
  if (polys.empty()) return Vec2::Zero();
  Vec2 centroid = Vec2::Zero();
  for (const SupportPolygon& poly : polys) {
    for (const Vec2& v : poly.vertices) centroid += v / static_cast<double>(poly.vertices.size() * polys.size());
  }
  if (polys.size() == 2) {
    std::vector<Vec2> shared;
    for (const Vec2& v : polys[0].vertices) {
      for (const Vec2& u : polys[1].vertices) {
        if ((u - v).norm() < kSharedVertexTolerance) shared.push_back(v);
      }
    }
    if (shared.size() == 2 && (0.5 * (shared[0] + shared[1]) - static_cop).norm() <= p.mpc.max_sway_onto_segment) {
      centroid = 0.5 * (shared[0] + shared[1]);
    }
  }
  const Vec2 aim = static_cop + p.mpc.sway_centering * (centroid - static_cop);
  return into_polygons(polys, aim, p.mpc.zmp_margin + p.mpc.sway_extra_inset) - static_cop;
}

Vec2 com_for_cop(const ControllerParams& p, const Disturbance& d, const Vec2& cop, double height) {
  const Vec3 ground = -(Vec3(0, 0, -p.mpc.mass * kGravity) + d.force);  // ground reaction
  const double fz = std::max(ground.z(), kMinNormalForce);
  const double dx = (d.torque.y() - height * ground.x()) / fz;
  const double dy = -(d.torque.x() + height * ground.y()) / fz;
  return cop - Vec2(dx, dy);
}

Vec2 static_zmp_offset(const ControllerParams& p, const Disturbance& d) {
  return -(com_for_cop(p, d, Vec2::Zero(), p.mpc.base_height + p.mpc.com_offset.z()));
}

}  // namespace zimp::controller
