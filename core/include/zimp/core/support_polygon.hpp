#pragma once
// Support polygon of the feet in contact and the signed ZMP margin.

#include <vector>

#include "zimp/core/types.hpp"

namespace zimp {

// A plane the feet are projected onto (along its normal) before the margin is taken. The
// default is the horizontal ground; on rough terrain pass a fitted plane.
struct ReferencePlane {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
};

// The convex hull of the contact points in the plane's 2-D coordinates, counter-clockwise.
// 1 point for one foot, 2 for a segment (also when 3 or 4 feet are collinear), 3-4 otherwise.
struct SupportPolygon {
  std::vector<Vec2> vertices;
};

// Least-squares plane through 3 or more points (normal pointing up); flat ground otherwise.
ReferencePlane fit_reference_plane(const std::vector<Vec3>& points);

// In-plane coordinates: the plane's own axes built from world x projected onto it.
Vec2 project_to_plane(const ReferencePlane& plane, const Vec3& p);

SupportPolygon support_polygon(const std::array<Vec3, kNumLegs>& feet, const std::array<bool, kNumLegs>& contact,
                               const ReferencePlane& plane = {});
SupportPolygon support_polygon_2d(std::vector<Vec2> points);

// Signed margin: distance from the point to the nearest edge, positive inside. For a segment or
// one foot (no area), minus the distance to it. NaN for an empty polygon (no feet in contact).
double support_polygon_margin(const SupportPolygon& polygon, const Vec2& point);

}  // namespace zimp
