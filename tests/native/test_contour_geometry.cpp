// Polygon predicates, marching squares and nesting against hand-computed truth.
#include <gtest/gtest.h>

#include <cmath>

#include "contours/contour_nesting.h"
#include "contours/marching_squares.h"
#include "contours/polygon_geometry.h"

namespace bf {
namespace {

Contour square(double x0, double y0, double side) {
  return {{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}};
}

TEST(ContourGeometry, Orient2dIsExactWhereNaiveArithmeticFails) {
  // Points on the line y = x, shifted by one ulp: the naive determinant
  // rounds to 0 or the wrong sign for many of these.
  const Eigen::Vector2d a(0.5, 0.5), b(12.0, 12.0);
  for (int i = 0; i < 64; ++i) {
    const double x = 0.5 + i * 0x1p-53;
    EXPECT_EQ(orient2d(a, b, {x, x}), 0) << i;
    EXPECT_EQ(orient2d(a, b, {x, std::nextafter(x, 1.0)}), 1) << i;
    EXPECT_EQ(orient2d(a, b, {x, std::nextafter(x, 0.0)}), -1) << i;
  }
  EXPECT_EQ(orient2d({0, 0}, {1, 0}, {0, 1}), 1);
  EXPECT_EQ(orient2d({0, 0}, {0, 1}, {1, 0}), -1);
}

TEST(ContourGeometry, SegmentIntersectionCases) {
  bool proper = false;
  EXPECT_TRUE(segmentsIntersect({0, 0}, {2, 2}, {0, 2}, {2, 0}, &proper));
  EXPECT_TRUE(proper);
  EXPECT_TRUE(segmentsIntersect({0, 0}, {2, 0}, {1, 0}, {1, 5}, &proper));  // T touch
  EXPECT_FALSE(proper);
  EXPECT_TRUE(segmentsIntersect({0, 0}, {2, 0}, {1, 0}, {3, 0}, &proper));  // collinear overlap
  EXPECT_FALSE(proper);
  EXPECT_TRUE(segmentsIntersect({0, 0}, {1, 0}, {1, 0}, {2, 0}));  // shared end point
  EXPECT_FALSE(segmentsIntersect({0, 0}, {1, 0}, {1.5, 0}, {2, 0}));  // collinear, disjoint
  EXPECT_FALSE(segmentsIntersect({0, 0}, {1, 1}, {0, 1}, {0.49, 0.51}));
  EXPECT_NEAR(segmentDistance({0, 0}, {1, 0}, {0.5, 0.3}, {0.5, 2}), 0.3, 1e-15);
}

TEST(ContourGeometry, AreaPerimeterAndContainment) {
  Contour s = square(1, 1, 2);
  EXPECT_DOUBLE_EQ(signedArea(s), 4.0);
  EXPECT_DOUBLE_EQ(perimeter(s), 8.0);
  Contour cw(s.rbegin(), s.rend());
  EXPECT_DOUBLE_EQ(signedArea(cw), -4.0);
  EXPECT_TRUE(pointInPolygon({2, 2}, s));
  EXPECT_TRUE(pointInPolygon({2, 2}, cw));
  EXPECT_FALSE(pointInPolygon({3.5, 2}, s));
  EXPECT_FALSE(pointInPolygon({2, 0.99}, s));
}

TEST(ContourGeometry, ConflictSearchFindsSelfCrossingTouchAndContact) {
  // Figure eight: edges 0 and 2 cross.
  Contour eight = {{0, 0}, {2, 2}, {2, 0}, {0, 2}};
  auto c = findEdgeConflicts({eight});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].contourA, 0);
  EXPECT_EQ(c[0].contourB, 0);
  EXPECT_EQ(c[0].edgeA, 0);
  EXPECT_EQ(c[0].edgeB, 2);
  EXPECT_TRUE(c[0].crossing);
  // Nested squares do not conflict; squares sharing a corner touch.
  EXPECT_TRUE(findEdgeConflicts({square(0, 0, 10), square(2, 2, 3)}).empty());
  auto t = findEdgeConflicts({square(0, 0, 1), square(1, 1, 1)});
  ASSERT_EQ(t.size(), 1u);
  EXPECT_FALSE(t[0].crossing);
  EXPECT_EQ(t[0].contourB, 1);
  // A gap of 0.05: not an intersection, but a contact at tolerance 0.1.
  std::vector<Contour> gap = {square(0, 0, 1), square(1.05, 0, 1)};
  EXPECT_TRUE(findEdgeConflicts(gap).empty());
  ConflictSearchOptions o;
  o.tolerance = 0.1;
  EXPECT_FALSE(findEdgeConflicts(gap, o).empty());
  std::vector<bool> raw = {true, true};
  o.exactOnly = &raw;
  EXPECT_TRUE(findEdgeConflicts(gap, o).empty());
  // A spike folding back on its own edge.
  Contour spike = {{0, 0}, {4, 0}, {4, 2}, {2, 2}, {3, 2}, {0, 2}};
  EXPECT_FALSE(findEdgeConflicts({spike}).empty());
}

TEST(ContourGeometry, ConflictSearchAgreesWithBruteForceOnRandomPolygons) {
  // Independent peer: all-pairs test with segmentsIntersect.
  uint32_t state = 12345;
  auto rnd = [&] { state = state * 1664525u + 1013904223u; return (state >> 8) / double(1 << 24); };
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Contour> cs(2);
    for (auto& c : cs) {
      const int n = 3 + static_cast<int>(rnd() * 10);
      const double cx = rnd() * 3, cy = rnd() * 3;
      for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n, r = 0.3 + rnd();
        c.emplace_back(cx + r * std::cos(a), cy + r * std::sin(a));
      }
    }
    bool brute = false;
    for (int a = 0; a < 2 && !brute; ++a)
      for (int b = a; b < 2 && !brute; ++b) {
        const int na = cs[a].size(), nb = cs[b].size();
        for (int i = 0; i < na && !brute; ++i)
          for (int j = (a == b ? i + 1 : 0); j < nb && !brute; ++j) {
            if (a == b && (j == i + 1 || (i == 0 && j == na - 1))) continue;
            brute = segmentsIntersect(cs[a][i], cs[a][(i + 1) % na], cs[b][j], cs[b][(j + 1) % nb]);
          }
      }
    EXPECT_EQ(!findEdgeConflicts(cs).empty(), brute) << trial;
  }
}

TEST(ContourGeometry, NestingDepthParentAndOrientation) {
  Section s;
  Contour outer = square(0, 0, 10), hole = square(2, 2, 6), island = square(4, 4, 2), other = square(20, 0, 1);
  std::reverse(outer.begin(), outer.end());  // given clockwise
  s.contours = {island, outer, other, hole};
  normalizeSection(s);
  EXPECT_EQ(s.depth, (std::vector<int>{2, 0, 0, 1}));
  EXPECT_EQ(s.parent, (std::vector<int>{3, -1, -1, 1}));
  EXPECT_GT(signedArea(s.contours[0]), 0);
  EXPECT_GT(signedArea(s.contours[1]), 0);
  EXPECT_GT(signedArea(s.contours[2]), 0);
  EXPECT_LT(signedArea(s.contours[3]), 0);
  EXPECT_EQ(s.contours[1][0], outer[0]);  // first point kept by the reversal
}

SampleGrid gridOf(int n, double step, const std::function<double(double, double)>& f) {
  SampleGrid g;
  g.nx = g.ny = n;
  g.step = step;
  g.u0 = g.v0 = -0.5 * (n - 1) * step;
  g.values.resize(n * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) g.values[i + n * j] = static_cast<float>(f(g.u0 + i * step, g.v0 + j * step));
  return g;
}

TEST(ContourMarchingSquares, DiskIsOneCounterClockwiseContourWithSubSampleAccuracy) {
  // f = 1 - r/R + 0.5 has its 0.5 iso-line at r = R exactly; linear
  // interpolation along edges is exact along the axes, close elsewhere.
  const double R = 7.3;
  SampleGrid g = gridOf(41, 0.5, [&](double u, double v) { return 0.5 + (R - std::hypot(u, v)) / R; });
  auto cs = marchingSquares(g, 0.5);
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_GT(signedArea(cs[0]), 0);
  for (const auto& p : cs[0]) EXPECT_NEAR(p.norm(), R, 0.02);
  EXPECT_NEAR(signedArea(cs[0]), M_PI * R * R, 0.01 * M_PI * R * R);
}

TEST(ContourMarchingSquares, SaddlesAndExactIsoValuesGiveSimpleDisjointContours) {
  // Checkerboard of 0/1 with many samples exactly 0.5: every cell a saddle or a tie.
  SampleGrid g = gridOf(24, 1.0, [](double u, double v) {
    int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
    if ((i * 7 + j * 3) % 5 == 0) return 0.5;
    return ((i + j) % 2 == 0) ? 1.0 : 0.0;
  });
  auto cs = marchingSquares(g, 0.5);
  ASSERT_FALSE(cs.empty());
  EXPECT_TRUE(findEdgeConflicts(cs).empty());
  for (const auto& c : cs) EXPECT_GE(c.size(), 4u);
  // Inside centre joins diagonal corners into one contour; outside centre separates them.
  SampleGrid joined = gridOf(4, 1.0, [](double u, double v) { return 0.0; });
  joined.values[1 + 4 * 1] = 1.0f, joined.values[2 + 4 * 2] = 1.0f;
  joined.values[2 + 4 * 1] = 0.4f, joined.values[1 + 4 * 2] = 0.4f;  // centre 0.7
  EXPECT_EQ(marchingSquares(joined, 0.5).size(), 1u);
  joined.values[2 + 4 * 1] = 0.0f, joined.values[1 + 4 * 2] = 0.0f;  // centre 0.5 -> inside (tie rule)
  EXPECT_EQ(marchingSquares(joined, 0.5).size(), 1u);
  joined.values[1 + 4 * 1] = 0.9f;  // centre 0.475 -> outside
  EXPECT_EQ(marchingSquares(joined, 0.5).size(), 2u);
}

}  // namespace
}  // namespace bf
