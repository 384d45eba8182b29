// Topological regions (shared/features/topological_regions.cpp, thesis
// Table 1) and extremal points (extremal_points.cpp, extremality.cpp,
// thesis Chapter III-D) on height fields whose regions and ridge lines are
// known analytically, meshed irregularly (feature_meshes.h).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "feature_error_stats.h"
#include "feature_meshes.h"
#include "features/surface_features.h"
#include "features/topological_regions.h"

namespace {

using namespace bf;
using namespace bf::test;

int nearestVertex(const TriangleMesh& m, double x, double y) {
  int best = 0;
  double bd = 1e300;
  for (size_t v = 0; v < m.vertices.size(); ++v) {
    const double d = std::hypot(m.vertices[v].x() - x, m.vertices[v].y() - y);
    if (d < bd) bd = d, best = static_cast<int>(v);
  }
  return best;
}

TEST(FeatureRegions, ClassificationFollowsTable1) {
  const double t = 0.1;
  EXPECT_EQ(classifyCurvatures(0.5, 0.3, t), RegionType::kProtrusion);   // thesis [-, -]
  EXPECT_EQ(classifyCurvatures(0.5, 0.05, t), RegionType::kProtrusion);  // [0, -]: ridge
  EXPECT_EQ(classifyCurvatures(-0.05, -0.5, t), RegionType::kDepression);  // [+, 0]: rut
  EXPECT_EQ(classifyCurvatures(-0.3, -0.5, t), RegionType::kDepression);
  EXPECT_EQ(classifyCurvatures(0.5, -0.5, t), RegionType::kSaddle);
  EXPECT_EQ(classifyCurvatures(0.05, -0.05, t), RegionType::kPlain);
  EXPECT_EQ(classifyCurvatures(0.0, 0.0, t), RegionType::kPlain);
  // R >= t always leaves one curvature with |k| >= t, so nothing falls through.
  for (double k1 = -1; k1 <= 1; k1 += 0.01)
    for (double k2 = -1; k2 <= k1; k2 += 0.01) {
      const RegionType r = classifyCurvatures(k1, k2, t);
      if (curvednessOf(k1, k2) >= t) EXPECT_NE(r, RegionType::kPlain) << k1 << " " << k2;
    }
}

// Egg crate z = A cos(x/s) cos(y/s): K has the sign of cos(x+y)cos(x-y) (in
// units of s), so the parabolic lines are x +- y = pi/2 + n pi and the regions
// are diamonds: protrusions around (m pi, n pi) with m + n even, depressions
// with m + n odd, saddles around ((m + 1/2) pi, (n + 1/2) pi).  Over
// [-3pi/2, 3pi/2]^2: 5 protrusions, 4 depressions, 16 saddles (boundary ones cut).
TEST(FeatureRegions, EggCrateRegionsHaveTheAnalyticTypesAndCounts) {
  const double s = 3.0, A = 1.5, L = 1.5 * M_PI * s;
  const TestSurface surf = heightFieldSurface(
      [=](double x, double y) { return A * std::cos(x / s) * std::cos(y / s); }, -L, L, -L, L, 110, 110);
  SurfaceFeatureOptions o;
  o.regions.flatness = 0.03;  // 1/mm; the crate's curvature scale is A / s^2 = 0.17
  auto f = surfaceFeatures(surf.mesh, o);
  ASSERT_TRUE(f) << f.message();
  const auto& r = f->regions;
  // One-sided fits at the mesh border can flip a lone border vertex: count the
  // regions that reach at least 3 edges into the interior.
  const MeshAdjacency adj = buildMeshAdjacency(surf.mesh);
  const std::vector<int> dist = boundaryDistance(adj);
  std::vector<char> interior(r.regionType.size(), 0);
  for (size_t v = 0; v < surf.mesh.vertices.size(); ++v)
    if (dist[v] > 3) interior[r.vertexRegion[v]] = 1;
  std::map<RegionType, int> count;
  for (size_t i = 0; i < r.regionType.size(); ++i)
    if (interior[i]) ++count[static_cast<RegionType>(r.regionType[i])];
  EXPECT_EQ(count[RegionType::kProtrusion], 5);
  EXPECT_EQ(count[RegionType::kDepression], 4);
  EXPECT_EQ(count[RegionType::kSaddle], 16);
  // The analytic centres carry the analytic types.
  auto typeAt = [&](double x, double y) {
    return static_cast<RegionType>(r.vertexType[nearestVertex(surf.mesh, x * s, y * s)]);
  };
  for (int m = -1; m <= 1; ++m)
    for (int n = -1; n <= 1; ++n)
      EXPECT_EQ(typeAt(m * M_PI, n * M_PI), (m + n) % 2 == 0 ? RegionType::kProtrusion : RegionType::kDepression)
          << m << " " << n;
  for (double m : {-1.0, 0.0})
    for (double n : {-1.0, 0.0}) EXPECT_EQ(typeAt((m + 0.5) * M_PI, (n + 0.5) * M_PI), RegionType::kSaddle);
  // Vertex-wise agreement with the analytic classification away from the parabolic lines.
  int agree = 0, total = 0;
  for (size_t v = 0; v < surf.mesh.vertices.size(); ++v) {
    if (dist[v] <= 3) continue;
    const SurfaceTruth t = surf.truth(static_cast<int>(v));
    if (std::min(std::abs(t.k1), std::abs(t.k2)) < 2 * o.regions.flatness && curvednessOf(t.k1, t.k2) > 2 * o.regions.flatness) continue;
    ++total;
    agree += classifyCurvatures(t.k1, t.k2, o.regions.flatness) == static_cast<RegionType>(r.vertexType[v]);
  }
  EXPECT_GT(agree, 0.99 * total);
  // The central protrusion touches the four saddles around it and no depression
  // except across the plain corners.
  const int centre = r.vertexRegion[nearestVertex(surf.mesh, 0, 0)];
  std::set<int> saddles;
  for (const auto& ab : r.adjacency) {
    const int other = ab[0] == centre ? ab[1] : ab[1] == centre ? ab[0] : -1;
    if (other >= 0 && static_cast<RegionType>(r.regionType[other]) == RegionType::kSaddle) saddles.insert(other);
  }
  EXPECT_EQ(saddles.size(), 4u);
  // Areas add up to the mesh area.
  double area = 0;
  for (double a : r.regionArea) area += a;
  double meshArea = 0;
  for (const auto& t : surf.mesh.triangles)
    meshArea += 0.5 * (surf.mesh.vertices[t[1]] - surf.mesh.vertices[t[0]]).cross(surf.mesh.vertices[t[2]] - surf.mesh.vertices[t[0]]).norm();
  EXPECT_NEAR(area, meshArea, 1e-9 * meshArea);
}

TEST(FeatureRegions, DefaultFlatnessIsRelativeToTheMedianCurvedness) {
  const TestSurface sphere = sphereSurface(10, 20);
  auto f = surfaceFeatures(sphere.mesh);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->regions.flatness, 0.25 * 0.1, 0.001);
  ASSERT_EQ(f->regions.regionType.size(), 1u);  // one protrusion: the whole sphere
  EXPECT_EQ(static_cast<RegionType>(f->regions.regionType[0]), RegionType::kProtrusion);
}

// Corrugation z = A (1 + 0.3 sin(y / 4s)) cos(x / s): the surface is symmetric
// about x = 0 and x = +-pi s, so k1 is extremal across those lines: a crest line
// at x = 0 (protrusion) and valley lines at x = +-pi s (depressions).
TEST(FeatureRegions, CrestAndValleyPointsLieOnTheAnalyticRidgeLines) {
  const double s = 2.0, A = 1.0, L = 1.5 * M_PI * s, W = 10.0;
  auto z = [=](double x, double y) { return A * (1 + 0.3 * std::sin(y / (4 * s))) * std::cos(x / s); };
  const TestSurface surf = heightFieldSurface(z, -L, L, -W, W, 120, 80);
  const double h = meanEdgeLength(surf.mesh);
  SurfaceFeatureOptions o;
  o.regions.flatness = 0.05;
  auto f = surfaceFeatures(surf.mesh, o);
  ASSERT_TRUE(f) << f.message();
  const auto& e = f->extremalPoints;
  const MeshAdjacency adj = buildMeshAdjacency(surf.mesh);
  const std::vector<int> dist = boundaryDistance(adj);
  int crests = 0, valleys = 0;
  std::set<int> crestBins, valleyBinsLeft, valleyBinsRight;
  double worst = 0;
  for (size_t i = 0; i < e.vertex.size(); ++i) {
    if (dist[e.vertex[i]] <= 3) continue;  // one-sided fits at the border
    const double x = e.position[3 * i], y = e.position[3 * i + 1];
    const int bin = static_cast<int>(std::floor(y));
    if (e.kind[i] == static_cast<std::uint8_t>(ExtremalKind::kCrest)) {
      ++crests;
      EXPECT_EQ(static_cast<RegionType>(f->regions.regionType[e.region[i]]), RegionType::kProtrusion);
      worst = std::max(worst, std::abs(x));
      crestBins.insert(bin);
    } else {
      ++valleys;
      EXPECT_EQ(static_cast<RegionType>(f->regions.regionType[e.region[i]]), RegionType::kDepression);
      const double off = std::abs(std::abs(x) - M_PI * s);
      worst = std::max(worst, off);
      (x < 0 ? valleyBinsLeft : valleyBinsRight).insert(bin);
    }
  }
  std::printf("crest points %d, valley points %d, worst distance to the analytic line %.3f mm (h = %.3f mm)\n", crests,
              valleys, worst, h);
  EXPECT_LE(worst, 0.5 * h);
  // Every 1 mm of each line (away from the ends) has a point.
  for (int b = -8; b < 8; ++b) {
    EXPECT_TRUE(crestBins.count(b)) << "crest line, y bin " << b;
    EXPECT_TRUE(valleyBinsLeft.count(b)) << "left valley line, y bin " << b;
    EXPECT_TRUE(valleyBinsRight.count(b)) << "right valley line, y bin " << b;
  }
  // And not much more than one point per edge length along each line.
  EXPECT_LT(crests, 3.0 * 2 * W / h);
}

TEST(FeatureRegions, ExtremalityMatchesTheAnalyticDerivative) {
  // z = A cos(x / s) near x = x0: k1 ~ A/s^2 cos(x/s) (1 + ...) varies along x.
  // Compare e_max with a central difference of the analytic k1 along the analytic t1.
  const double s = 2.0, A = 0.5, L = 1.5 * M_PI * s;
  const TestSurface surf = heightFieldSurface([=](double x, double y) { return A * std::cos(x / s); }, -L, L, -6, 6, 160, 40);
  auto f = surfaceFeatures(surf.mesh);
  ASSERT_TRUE(f);
  const MeshAdjacency adj = buildMeshAdjacency(surf.mesh);
  const std::vector<int> dist = boundaryDistance(adj);
  std::vector<double> err;
  for (size_t v = 0; v < surf.mesh.vertices.size(); ++v) {
    if (dist[v] <= 3) continue;
    const SurfaceTruth t = surf.truth(static_cast<int>(v));
    if (t.k1 < 0.2 * A / (s * s)) continue;  // k1 is the cross-fold curvature only on the convex side
    const double step = 1e-3;
    const Eigen::Vector3d p = surf.clean[v];
    auto k1At = [&](double dx) {
      Eigen::Vector3d q(p.x() + dx, p.y(), 0);
      q.z() = A * std::cos(q.x() / s);
      return surf.implicit ? implicitTruth(surf.implicit, q).k1 : 0.0;
    };
    // d/ds along the surface in the x direction (t1 ~ x there).
    const double dsdx = std::sqrt(1 + std::pow(A / s * std::sin(p.x() / s), 2));
    double analytic = (k1At(step) - k1At(-step)) / (2 * step) / dsdx;
    const Eigen::Vector3d d1(f->curvatures.direction1[3 * v], f->curvatures.direction1[3 * v + 1], f->curvatures.direction1[3 * v + 2]);
    if (d1.x() < 0) analytic = -analytic;  // e_max follows the stored direction's sign
    err.push_back(std::abs(f->extremality.eMax[v] - analytic) / (A / (s * s * s)));
  }
  ASSERT_GT(err.size(), 500u);
  const double p50 = percentile(err, 0.5), p95 = percentile(err, 0.95);
  std::printf("e_max error relative to A/s^3: p50 %.3f, p95 %.3f\n", p50, p95);
  EXPECT_LT(p50, 0.05);
  EXPECT_LT(p95, 0.25);
}

}  // namespace
