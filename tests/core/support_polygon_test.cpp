#include <gtest/gtest.h>

#include "zimp/core/support_polygon.hpp"

namespace zimp {
namespace {

// FR, FL, RR, RL on a 0.48 x 0.30 rectangle.
const std::array<Vec3, kNumLegs> kFeet = {Vec3(0.24, -0.15, 0), Vec3(0.24, 0.15, 0), Vec3(-0.24, -0.15, 0), Vec3(-0.24, 0.15, 0)};

double margin(const std::array<bool, kNumLegs>& contact, Vec2 p) { return support_polygon_margin(support_polygon(kFeet, contact), p); }

TEST(SupportPolygon, FourFeetCentreIsHalfTheWidth) {
  EXPECT_NEAR(margin({true, true, true, true}, Vec2(0, 0)), 0.15, 1e-12);
  EXPECT_NEAR(margin({true, true, true, true}, Vec2(0.20, 0.0)), 0.04, 1e-12);
  EXPECT_NEAR(margin({true, true, true, true}, Vec2(0.30, 0.0)), -0.06, 1e-12);
  EXPECT_NEAR(margin({true, true, true, true}, Vec2(0.27, 0.19)), -0.05, 1e-12);  // beyond a corner
  EXPECT_EQ(support_polygon(kFeet, {true, true, true, true}).vertices.size(), 4u);
}

TEST(SupportPolygon, TriangleWhenOneFootSwings) {
  // FL swings: triangle FR, RR, RL. Its hypotenuse runs from FR (0.24,-0.15) to RL (-0.24,0.15).
  const std::array<bool, kNumLegs> c = {true, false, true, true};
  const Vec2 p(-0.1, -0.05);
  const Vec2 a(0.24, -0.15), b(-0.24, 0.15);
  const Vec2 d = (b - a).normalized();
  const double to_hyp = std::abs((p - a).x() * d.y() - (p - a).y() * d.x());
  EXPECT_NEAR(margin(c, p), std::min({to_hyp, p.y() + 0.15, p.x() + 0.24}), 1e-12);
  EXPECT_NEAR(margin(c, Vec2(0.0, 0.0)), 0.0, 1e-12);  // the centre is on the diagonal
  EXPECT_LT(margin(c, Vec2(0.1, 0.1)), 0.0);
}

TEST(SupportPolygon, TwoFeetIsMinusDistanceToTheSegment) {
  const std::array<bool, kNumLegs> c = {true, false, false, true};  // diagonal FR-RL
  EXPECT_NEAR(margin(c, Vec2(0.0, 0.0)), 0.0, 1e-12);
  const Vec2 p(0.1, 0.1);
  const double dist = std::abs(0.1 * 0.30 / std::hypot(0.48, 0.30) + 0.1 * 0.48 / std::hypot(0.48, 0.30));
  EXPECT_NEAR(margin(c, p), -dist, 1e-12);
  EXPECT_NEAR(margin(c, Vec2(0.34, -0.15)), -0.10, 1e-12);  // past the FR end
}

TEST(SupportPolygon, OneFootIsMinusDistanceToIt) {
  EXPECT_NEAR(margin({false, false, true, false}, Vec2(-0.24 + 0.03, -0.15 + 0.04)), -0.05, 1e-12);
}

TEST(SupportPolygon, NoFootGivesNaN) { EXPECT_TRUE(std::isnan(margin({false, false, false, false}, Vec2(0, 0)))); }

TEST(SupportPolygon, CollinearFeetAreASegment) {
  const SupportPolygon p = support_polygon_2d({Vec2(0, 0), Vec2(0.1, 0), Vec2(0.3, 0)});
  ASSERT_EQ(p.vertices.size(), 2u);
  EXPECT_NEAR(support_polygon_margin(p, Vec2(0.2, 0.05)), -0.05, 1e-12);
}

TEST(SupportPolygon, NonCoplanarFeetAreProjectedOntoTheReferencePlane) {
  std::array<Vec3, kNumLegs> feet = kFeet;
  feet[0].z() = 0.05;  // FR on a stone
  // Projected along z onto flat ground: the same rectangle as before.
  EXPECT_NEAR(support_polygon_margin(support_polygon(feet, {true, true, true, true}), Vec2(0, 0)), 0.15, 1e-12);
  // A fitted plane through a uniformly tilted set of feet keeps in-plane distances.
  std::array<Vec3, kNumLegs> tilted = kFeet;
  for (Vec3& f : tilted) f.z() = 0.2 * f.x();
  const ReferencePlane plane = fit_reference_plane({tilted.begin(), tilted.end()});
  EXPECT_TRUE(plane.normal.isApprox(Vec3(-0.2, 0, 1).normalized(), 1e-9));
  const SupportPolygon poly = support_polygon(tilted, {true, true, true, true}, plane);
  EXPECT_NEAR(support_polygon_margin(poly, project_to_plane(plane, Vec3(0, 0, 0))), 0.15, 1e-9);
  const Vec3 near_front = Vec3(0.2, 0, 0.04);  // on the plane, 0.04 * sqrt(1.04) from the front edge
  EXPECT_NEAR(support_polygon_margin(poly, project_to_plane(plane, near_front)), 0.04 * std::sqrt(1.04), 1e-9);
}

}  // namespace
}  // namespace zimp
