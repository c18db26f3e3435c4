#include "zimp/controller/foothold_edges.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

namespace zimp::controller {
namespace {

// The columns of the map around a point, fetched once: an octree lookup walks a column down
// voxel by voxel, and a foothold's candidates share their columns.
class Patch {
 public:
  Patch(const TerrainMap& map, const Vec2& centre, double radius) : cell_(map.resolution()) {
    x0_ = static_cast<int>(std::floor((centre.x() - radius) / cell_));
    y0_ = static_cast<int>(std::floor((centre.y() - radius) / cell_));
    nx_ = static_cast<int>(std::floor((centre.x() + radius) / cell_)) - x0_ + 1;
    ny_ = static_cast<int>(std::floor((centre.y() + radius) / cell_)) - y0_ + 1;
    heights_.resize(static_cast<std::size_t>(nx_ * ny_));
    for (int j = 0; j < ny_; ++j) {
      for (int i = 0; i < nx_; ++i) {
        heights_[index(i, j)] = map.height_at((x0_ + i + 0.5) * cell_, (y0_ + j + 0.5) * cell_);
      }
    }
  }

  // Distance from p to the nearest side shared by two columns of the patch whose heights differ
  // by at least `step`, capped at `cap`.
  double distance_to_edge(const Vec2& p, double step, double cap) const {
    double best = cap;
    for (int j = 0; j < ny_; ++j) {
      for (int i = 0; i < nx_; ++i) {
        const std::optional<double>& h = heights_[index(i, j)];
        if (!h) continue;
        const double x_side = (x0_ + i + 1) * cell_, y_side = (y0_ + j + 1) * cell_;
        if (i + 1 < nx_ && is_step(*h, heights_[index(i + 1, j)], step)) {
          best = std::min(best, to_segment(p, {x_side, y_side - cell_}, {x_side, y_side}));
        }
        if (j + 1 < ny_ && is_step(*h, heights_[index(i, j + 1)], step)) {
          best = std::min(best, to_segment(p, {x_side - cell_, y_side}, {x_side, y_side}));
        }
      }
    }
    return best;
  }

 private:
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j * nx_ + i); }
  static bool is_step(double h, const std::optional<double>& other, double step) {
    return other && std::abs(*other - h) >= step;
  }
  static double to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 ab = b - a;
    const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (p - (a + s * ab)).norm();
  }

  double cell_;
  int x0_ = 0, y0_ = 0, nx_ = 0, ny_ = 0;
  std::vector<std::optional<double>> heights_;
};

}  // namespace

double distance_to_edge(const TerrainMap& map, const Vec2& xy, double step, double reach) {
  return Patch(map, xy, reach).distance_to_edge(xy, step, reach);
}

Vec2 foothold_off_edges(const TerrainMap& map, const Vec2& xy, const FootholdEdgeParams& edges) {
  if (edges.clearance <= 0.0) return xy;
  // An edge nearer than the clearance is a side between two columns that both reach within the
  // clearance of xy: the common case, no edge near, reads those (nine at most for a clearance
  // below a cell).
  if (Patch(map, xy, edges.clearance).distance_to_edge(xy, edges.step, edges.clearance) >= edges.clearance) return xy;
  const Patch patch(map, xy, edges.search + edges.clearance);
  const double h = 0.5 * map.resolution();
  const int n = static_cast<int>(std::floor(edges.search / h));
  // Candidates nearest first; at equal distance in a fixed order, so the choice is the same bits
  // on every run.
  std::vector<std::array<int, 2>> offsets;
  for (int b = -n; b <= n; ++b) {
    for (int a = -n; a <= n; ++a) {
      if ((a * a + b * b) * h * h <= edges.search * edges.search) offsets.push_back({a, b});
    }
  }
  std::stable_sort(offsets.begin(), offsets.end(),
                   [](const auto& l, const auto& r) { return l[0] * l[0] + l[1] * l[1] < r[0] * r[0] + r[1] * r[1]; });
  Vec2 farthest = xy;
  double farthest_distance = -1.0;
  for (const auto& [a, b] : offsets) {
    const Vec2 candidate = xy + h * Vec2(a, b);
    const double d = patch.distance_to_edge(candidate, edges.step, edges.clearance);
    if (d >= edges.clearance) return candidate;
    if (d > farthest_distance) {
      farthest_distance = d;
      farthest = candidate;
    }
  }
  return farthest;
}

}  // namespace zimp::controller
