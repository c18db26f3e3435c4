#include "zimp/core/support_polygon.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace zimp {
namespace {

double cross2(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len_sq = ab.squaredNorm();
  const double t = len_sq > 0 ? std::clamp((p - a).dot(ab) / len_sq, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Points closer than this (m) are one point; hulls thinner than this are segments.
constexpr double kGeometryTolerance = 1e-9;

}  // namespace

ReferencePlane fit_reference_plane(const std::vector<Vec3>& points) {
  if (points.size() < 3) return {};
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  Mat3 scatter = Mat3::Zero();
  for (const Vec3& p : points) scatter += (p - centroid) * (p - centroid).transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> solver(scatter);
  Vec3 normal = solver.eigenvectors().col(0);  // smallest spread
  if (solver.eigenvalues()[1] < kGeometryTolerance * kGeometryTolerance) return {centroid, Vec3::UnitZ()};  // collinear
  if (normal.z() < 0) normal = -normal;
  return {centroid, normal.normalized()};
}

Vec2 project_to_plane(const ReferencePlane& plane, const Vec3& p) {
  const Vec3 n = plane.normal.normalized();
  Vec3 ex = Vec3::UnitX() - n * n.x();
  if (ex.norm() < 1e-9) ex = Vec3::UnitY() - n * n.y();
  ex.normalize();
  const Vec3 ey = n.cross(ex);
  // Origin at the world origin's projection, so flat ground keeps world x and y.
  const Vec3 origin = n * n.dot(plane.point);
  return {(p - origin).dot(ex), (p - origin).dot(ey)};
}

SupportPolygon support_polygon_2d(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  pts.erase(std::unique(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) { return (a - b).norm() < kGeometryTolerance; }),
            pts.end());
  if (pts.size() <= 2) return {pts};
  // Andrew's monotone chain, counter-clockwise, collinear points dropped.
  std::vector<Vec2> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross2(hull[k - 2], hull[k - 1], pts[i]) <= kGeometryTolerance) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(hull[k - 2], hull[k - 1], pts[i - 1]) <= kGeometryTolerance) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  if (hull.size() < 3) return {{pts.front(), pts.back()}};  // collinear: the extreme points
  return {hull};
}

SupportPolygon support_polygon(const std::array<Vec3, kNumLegs>& feet, const std::array<bool, kNumLegs>& contact,
                               const ReferencePlane& plane) {
  std::vector<Vec2> pts;
  for (int i = 0; i < kNumLegs; ++i) {
    if (contact[static_cast<std::size_t>(i)]) pts.push_back(project_to_plane(plane, feet[static_cast<std::size_t>(i)]));
  }
  return support_polygon_2d(std::move(pts));
}

double support_polygon_margin(const SupportPolygon& polygon, const Vec2& p) {
  const auto& v = polygon.vertices;
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (v.size() == 1) return -(p - v[0]).norm();
  if (v.size() == 2) return -distance_to_segment(p, v[0], v[1]);
  bool inside = true;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2& a = v[i];
    const Vec2& b = v[(i + 1) % v.size()];
    nearest = std::min(nearest, distance_to_segment(p, a, b));
    if (cross2(a, b, p) < 0) inside = false;
  }
  return inside ? nearest : -nearest;
}

}  // namespace zimp
