// The nesting repair on analytic shapes: a sphere inside a larger one, the
// inner with a bump through the outer at its north pole and the outer with a
// dent into the inner at its south pole.  Away from the poles the two are
// 0.2 mm apart and nothing may move; after the repair the inner lies strictly
// inside (CGAL's ray casting and exact triangle intersection,
// surface_nesting.h) and neither surface meets itself.
#include <gtest/gtest.h>

#include <cmath>

#include "anatomy/nesting_repair.h"
#include "reconstruct/self_intersection.h"
#include "column_meshes.h"

namespace bf {
namespace {

using test::icosphere;

const Eigen::Matrix3d kTurn =
    (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX())).toRotationMatrix();

// A smooth bump of `height` (mm, radial) over the cap within `angle` (radians) of the axis `pole`.
void bump(TriangleMesh& m, const Eigen::Vector3d& pole, double angle, double height) {
  for (auto& p : m.vertices) {
    const double a = std::acos(std::clamp(p.normalized().dot(pole), -1.0, 1.0));
    if (a >= angle) continue;
    const double w = 0.5 * (1 + std::cos(M_PI * a / angle));
    p += height * w * p.normalized();
  }
}

TEST(NestingRepair, PushesABumpAndADentApartAndMovesNothingElse) {
  TriangleMesh white = icosphere(9.8, 4), pial = icosphere(10.0, 4, Eigen::Vector3d::Zero(), kTurn);
  bump(white, Eigen::Vector3d::UnitZ(), 0.5, 0.5);   // 0.3 mm through the pial at the north pole
  bump(pial, -Eigen::Vector3d::UnitZ(), 0.5, -0.5);  // 0.3 mm into the white at the south pole
  const TriangleMesh white0 = white, pial0 = pial;
  auto first = measureNesting(white, pial);
  ASSERT_TRUE(first.isOk()) << first.message();
  ASSERT_GT(first->outside, 0);
  ASSERT_TRUE(first->surfacesIntersect);

  auto repair = repairNesting(white, pial);
  ASSERT_TRUE(repair.isOk()) << repair.message();
  auto after = measureNesting(white, pial);
  ASSERT_TRUE(after.isOk());
  EXPECT_EQ(after->outside, 0);
  EXPECT_EQ(after->on, 0);
  EXPECT_FALSE(after->surfacesIntersect);
  EXPECT_GT(after->minMm, 0.0);
  EXPECT_GT(repair->whiteVerticesMoved, 0);
  EXPECT_GT(repair->pialVerticesMoved, 0);
  EXPECT_TRUE(repair->selfIntersectionFree);
  EXPECT_EQ(*meshSelfIntersects(white), SelfIntersection::none);
  EXPECT_EQ(*meshSelfIntersects(pial), SelfIntersection::none);
  // The repair's own summary agrees with a fresh measurement.
  const SurfaceNesting summary = restrictNesting(repair->after, white);
  EXPECT_EQ(summary.outside, after->outside);
  EXPECT_EQ(summary.crossingTriangles, after->crossingTriangles);
  // Local: near the equator, 0.2 mm apart, nothing moved; no step beyond 4 rounds of 0.25 mm.
  for (size_t v = 0; v < white.vertices.size(); ++v) {
    if (std::abs(white0.vertices[v].normalized().z()) < 0.6) EXPECT_EQ(white.vertices[v], white0.vertices[v]);
    EXPECT_LE((white.vertices[v] - white0.vertices[v]).norm(), 4 * 0.25 + 1e-9);
  }
  for (size_t v = 0; v < pial.vertices.size(); ++v)
    if (std::abs(pial0.vertices[v].normalized().z()) < 0.6) EXPECT_EQ(pial.vertices[v], pial0.vertices[v]);
}

TEST(NestingRepair, ARegionLimitsWhatMoves) {
  TriangleMesh white = icosphere(9.8, 4), pial = icosphere(10.0, 4, Eigen::Vector3d::Zero(), kTurn);
  bump(white, Eigen::Vector3d::UnitZ(), 0.5, 0.5);
  bump(white, -Eigen::Vector3d::UnitZ(), 0.5, 0.5);
  const TriangleMesh white0 = white;
  std::vector<uint8_t> north(white.vertices.size());
  for (size_t v = 0; v < north.size(); ++v) north[v] = white.vertices[v].z() > 0;
  auto repair = repairNesting(white, pial, north);
  ASSERT_TRUE(repair.isOk()) << repair.message();
  const SurfaceNesting northAfter = restrictNesting(repair->after, white, north);
  EXPECT_EQ(northAfter.outside, 0);
  EXPECT_FALSE(northAfter.surfacesIntersect);
  for (size_t v = 0; v < white.vertices.size(); ++v)
    if (white0.vertices[v].z() < -5) EXPECT_EQ(white.vertices[v], white0.vertices[v]);
  EXPECT_GT(restrictNesting(repair->after, white).outside, 0);  // the south bump is left, for the caller to report
}

TEST(NestingRepair, RefusesSwappedSurfacesAndLeavesThemAsTheyWere) {
  TriangleMesh white = icosphere(10.0, 3), pial = icosphere(9.0, 3, Eigen::Vector3d::Zero(), kTurn);
  const TriangleMesh white0 = white, pial0 = pial;
  auto repair = repairNesting(white, pial);
  ASSERT_FALSE(repair.isOk());
  EXPECT_NE(repair.message().find("white vertices are outside"), std::string::npos) << repair.message();
  EXPECT_EQ(white.vertices, white0.vertices);
  EXPECT_EQ(pial.vertices, pial0.vertices);
}

}  // namespace
}  // namespace bf
