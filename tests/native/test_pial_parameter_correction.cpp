// Tests of bf::correctPialParameters (native/macro/pial_parameter_correction.cpp)
// on an analytic pial surface the first patch misses: a height field
// z = A sin(pi x / 5) sin(pi y / 5) over a 10 mm square, whose first patch was
// fitted to data that saw none of the bumps (as column ends that skip the
// pial's own folds do).  One round must bring the patch onto the surface's
// vertices; nodes outside the surface's triangles keep their data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "macro/pial_parameter_correction.h"
#include "splines/grid_surface_fit.h"
#include "splines/point_inversion.h"

namespace {

using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kAmplitude = 1.0;  // mm

double height(double x, double y) { return kAmplitude * std::sin(kPi * x / 5) * std::sin(kPi * y / 5); }

// The height field over [0, width] x [0, 10] mm, n x n vertices, triangles counter-clockwise seen from +z
// (the orientation of a patch whose u runs along x and v along y).
bf::TriangleMesh heightField(int n, double width) {
  bf::TriangleMesh m;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = width * i / (n - 1), y = 10.0 * j / (n - 1);
      m.vertices.emplace_back(x, y, height(x, y));
    }
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int a = i * n + j, b = (i + 1) * n + j, c = (i + 1) * n + j + 1, d = i * n + j + 1;
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  return m;
}

struct Correction {
  bf::TriangleMesh pial;
  std::vector<int> element;
  std::vector<Eigen::Vector2d> start;
  std::vector<bf::BSplineSurface> patches;
  std::vector<bf::PialGrid> grids;
  bf::GridSurfaceFitOptions fit;
  std::vector<double> knots;
};

// One element over the 10 mm square; its first data the flat square (no bump seen), fitted on 6 interior
// knots.
Correction flatStart(double width) {
  Correction s;
  s.pial = heightField(41, width);
  const int n = static_cast<int>(s.pial.vertices.size());
  s.element.assign(n, 0);
  for (const Vector3d& p : s.pial.vertices) s.start.emplace_back(p.x() / 10, p.y() / 10);
  bf::PialGrid g;
  for (int i = 0; i < 24; ++i) g.u.push_back(i / 23.0), g.v.push_back(i / 23.0);
  for (double u : g.u)
    for (double v : g.v) g.values.insert(g.values.end(), {10 * u, 10 * v, 0.0});
  s.grids = {g};
  for (int i = 1; i <= 6; ++i) s.knots.push_back(i / 7.0);
  s.fit.smoothing = 0;  // least squares on the knots: the test measures the data, not the smoothing
  auto first = bf::fitGridSurfaceOnKnots(g.u, g.v, g.values, 3, s.fit, s.knots, s.knots);
  EXPECT_TRUE(first) << first.message();
  if (first) s.patches = {*first};
  return s;
}

// The largest distance of the surface's vertices to the patch (their closest points).
double largestDistance(const bf::BSplineSurface& patch, const bf::TriangleMesh& m) {
  double worst = 0;
  for (const Vector3d& p : m.vertices) {
    bf::PointInversionOptions o;
    o.hasStart = true;
    o.startU = std::clamp(p.x() / 10, 0.0, 1.0);
    o.startV = std::clamp(p.y() / 10, 0.0, 1.0);
    auto inv = bf::invertPoint(patch, p, o);
    EXPECT_TRUE(inv);
    if (inv) worst = std::max(worst, inv->distance);
  }
  return worst;
}

TEST(PialParameterCorrection, OneRoundPutsThePatchOnTheSurfaceItMissed) {
  Correction s = flatStart(10);
  ASSERT_EQ(s.patches.size(), 1u);
  const double before = largestDistance(s.patches[0], s.pial);
  EXPECT_GT(before, 0.9 * kAmplitude);
  int refits = 0;
  auto stats = bf::correctPialParameters(
      s.pial, s.element, s.start, false, s.patches, s.grids, 1, [&](int k, const bf::PialGrid& g) {
        EXPECT_EQ(k, 0);
        ++refits;
        return bf::fitGridSurfaceOnKnots(g.u, g.v, g.values, 3, s.fit, s.knots, s.knots);
      });
  ASSERT_TRUE(stats) << stats.message();
  EXPECT_EQ(refits, 1);
  EXPECT_EQ(stats->rounds, 1);
  EXPECT_EQ(stats->nodes, 24 * 24);
  // The border nodes lie on the laid-out triangles' border; a vertex whose closest point is on the patch's
  // border is left out, so a ring of nodes may keep its datum.
  EXPECT_GE(stats->resampledNodes, 22 * 22);
  const double after = largestDistance(s.patches[0], s.pial);
  // The data are the linear triangles' points (41 vertices over 10 mm: chord error A (pi h / 5)^2 / 8 =
  // 0.0154 mm).
  EXPECT_LT(after, 0.03) << "before " << before;
  // The patch keeps its knots (neighbours share a side's knot vector).
  EXPECT_EQ(s.patches[0].knotsU.size(), s.knots.size() + 8);
  EXPECT_EQ(s.patches[0].knotsV.size(), s.knots.size() + 8);
}

TEST(PialParameterCorrection, LaysTheTrianglesOutAtGivenParametersFirst) {
  // The given parameters are the truth here (u = x / 10, v = y / 10); a start far off would be inverted to
  // the flat patch's closest point, which is the same, so the start is moved to tell the two apart: laid out
  // at (0.5 + (u - 0.5) / 2, ...), the data shrink into the middle of the square, and the patch with them.
  Correction s = flatStart(10);
  ASSERT_EQ(s.patches.size(), 1u);
  for (auto& p : s.start) p = Eigen::Vector2d::Constant(0.5) + 0.5 * (p - Eigen::Vector2d::Constant(0.5));
  auto stats = bf::correctPialParameters(
      s.pial, s.element, s.start, true, s.patches, s.grids, 1, [&](int, const bf::PialGrid& g) {
        return bf::fitGridSurfaceOnKnots(g.u, g.v, g.values, 3, s.fit, s.knots, s.knots);
      });
  ASSERT_TRUE(stats) << stats.message();
  // The patch's middle is the surface's middle (5, 5, 0); its point at (0.625, 0.5) is the surface's at x
  // = 7.5 (the flat data said 6.25), and the nodes beyond the laid-out square keep the flat data.
  const Eigen::VectorXd middle = bf::evaluateSurface(s.patches[0], 0.5, 0.5);
  EXPECT_NEAR(middle[0], 5, 0.05);
  EXPECT_NEAR(middle[1], 5, 0.05);
  const Eigen::VectorXd inner = bf::evaluateSurface(s.patches[0], 0.625, 0.5);
  EXPECT_NEAR(inner[0], 7.5, 0.1);
  EXPECT_NEAR(inner[2], height(7.5, 5), 0.05);
  EXPECT_LT(stats->resampledNodes, stats->nodes / 2);
}

TEST(PialParameterCorrection, NodesOutsideTheSurfaceKeepTheirData) {
  // The surface covers x in [0, 6] only: the nodes beyond keep the flat data.
  Correction s = flatStart(6);
  ASSERT_EQ(s.patches.size(), 1u);
  const std::vector<double> first = s.grids[0].values;
  auto stats = bf::correctPialParameters(
      s.pial, s.element, s.start, false, s.patches, s.grids, 1, [&](int, const bf::PialGrid& g) {
        return bf::fitGridSurfaceOnKnots(g.u, g.v, g.values, 3, s.fit, s.knots, s.knots);
      });
  ASSERT_TRUE(stats) << stats.message();
  int beyond = 0, changedBeyond = 0, within = 0, changedWithin = 0;
  for (size_t i = 0; i < s.grids[0].u.size(); ++i)
    for (size_t j = 0; j < s.grids[0].v.size(); ++j) {
      const size_t q = (i * s.grids[0].v.size() + j) * 3 + 2;
      const bool changed = s.grids[0].values[q] != first[q];
      if (s.grids[0].u[i] > 0.65) ++beyond, changedBeyond += changed;
      if (s.grids[0].u[i] < 0.5 && s.grids[0].v[j] > 0.1 && s.grids[0].v[j] < 0.9)
        ++within, changedWithin += changed;
    }
  EXPECT_GT(beyond, 0);
  EXPECT_EQ(changedBeyond, 0);
  // Inside, every node off the bumps' zero lines takes the surface's height.
  EXPECT_GE(changedWithin, within * 9 / 10);
  EXPECT_LT(stats->resampledNodes, stats->nodes);
}

TEST(PialParameterCorrection, MismatchedSizesAreRefused) {
  Correction s = flatStart(10);
  s.start.pop_back();
  auto stats = bf::correctPialParameters(
      s.pial, s.element, s.start, false, s.patches, s.grids, 1,
      [&](int, const bf::PialGrid&) { return bf::Result<bf::BSplineSurface>::fail("not called"); });
  ASSERT_FALSE(stats);
  EXPECT_NE(stats.message().find("sizes do not match"), std::string::npos) << stats.message();
}

}  // namespace
