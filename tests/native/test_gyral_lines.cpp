// Gyral lines of symmetry and ribs (shared/anatomy/gyral_line_of_symmetry.h,
// gyral_ribs.h) and the heat-method distance under them, against analytic
// truth on labelled irregular meshes (tests/native/feature_meshes.h): a band
// between two parallels of a sphere (crest = the middle parallel), a
// sinusoidal fold between two fundi (crest = the fold's top line), an L strip
// (one rib at the corner, 90 degrees), a strip bent by 60 degrees, an arc band
// that curves evenly (no rib) and a polar cap inside one neighbour (a dome: no
// line).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>

#include <Eigen/Eigenvalues>

#include "anatomy/gyral_ribs.h"
#include "anatomy/level_set_polylines.h"
#include "core/parallel.h"
#include "feature_meshes.h"
#include "surfaces/heat_geodesics.h"
#include "surfaces/mesh_adjacency.h"

namespace bf {
namespace {

constexpr double kDeg = M_PI / 180;

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

std::vector<int> labelsWhere(const TriangleMesh& mesh, const std::function<bool(const Eigen::Vector3d&)>& inside) {
  std::vector<int> labels(mesh.vertices.size(), 0);
  for (size_t v = 0; v < labels.size(); ++v) labels[v] = inside(mesh.vertices[v]) ? 1 : 0;
  return labels;
}

GyralLines linesOf(const TriangleMesh& mesh, const std::vector<int>& labels, double* msPer10k = nullptr,
                   const GyralLinesOptions& options = {}) {
  const MeshAdjacency adjacency = buildMeshAdjacency(mesh);
  const auto start = std::chrono::steady_clock::now();
  Result<GyralLines> r = gyralLines(mesh, adjacency, labels, 1, {}, options);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(r.isOk()) << r.message();
  if (!r) return {};
  if (msPer10k) *msPer10k = ms * 1e4 / r->regionVertices;
  return *r;
}

// Unit tangent of a polyline at its point nearest `p` (chord over +-2 mm).
Eigen::Vector3d tangentNear(const Polyline3& line, const Eigen::Vector3d& p) {
  size_t best = 0;
  for (size_t i = 1; i < line.size(); ++i)
    if ((line[i] - p).norm() < (line[best] - p).norm()) best = i;
  size_t lo = best, hi = best;
  while (lo > 0 && (line[lo] - line[best]).norm() < 2) --lo;
  while (hi + 1 < line.size() && (line[hi] - line[best]).norm() < 2) ++hi;
  return (line[hi] - line[lo]).normalized();
}

TEST(HeatGeodesics, GreatCircleDistanceOnASphere) {
  const double R = 30;
  const test::TestSurface s = test::sphereSurface(R, 30);
  Result<HeatGeodesics> g = HeatGeodesics::build(s.mesh);
  ASSERT_TRUE(g.isOk()) << g.message();
  int source = 0;
  for (int v = 0; v < static_cast<int>(s.mesh.vertices.size()); ++v)
    if (s.mesh.vertices[v].z() > s.mesh.vertices[source].z()) source = v;
  const Eigen::Vector3d pole = s.mesh.vertices[source].normalized();
  const std::vector<double> d = g->distance({source});
  std::vector<double> err, relative;
  for (size_t v = 0; v < d.size(); ++v) {
    const double truth = R * std::acos(std::clamp(pole.dot(s.mesh.vertices[v].normalized()), -1.0, 1.0));
    if (truth < 0.8 * M_PI * R) err.push_back(std::abs(d[v] - truth));
    if (truth > 5 && truth < 0.8 * M_PI * R) relative.push_back(std::abs(d[v] - truth) / truth);
  }
  const double p95 = percentile(err, 0.95), h = g->meanEdgeLength();
  std::printf("heat geodesics, sphere R %.0f, h %.2f mm: |error| median %.3f p95 %.3f mm, relative median %.4f\n", R,
              h, percentile(err, 0.5), p95, percentile(relative, 0.5));
  // Crane et al. report mean relative errors of 1-3 % on meshes of this size.
  EXPECT_LT(p95, h);
  EXPECT_LT(percentile(relative, 0.5), 0.02);
}

// Sphere R 40, gyrus between the parallels at 20 and 40 degrees, longitude
// 30..330 (a wedge of 60 degrees unlabelled, like the phantom's medial cut).
TEST(GyralLines, SphereBandCrestIsTheMiddleParallel) {
  const double R = 40;
  const test::TestSurface s = test::parametricSurface(
      [=](double lon, double lat) {
        return Eigen::Vector3d(R * std::cos(lat) * std::cos(lon), R * std::cos(lat) * std::sin(lon), R * std::sin(lat));
      },
      [=](const Eigen::Vector3d& p) { return p.norm() - R; }, 0, 2 * M_PI, 5 * kDeg, 55 * kDeg, 240, 36, true, false,
      0.4, 11);
  auto latOf = [](const Eigen::Vector3d& p) { return std::asin(p.z() / p.norm()); };
  auto lonOf = [](const Eigen::Vector3d& p) {
    const double a = std::atan2(p.y(), p.x());
    return a < 0 ? a + 2 * M_PI : a;
  };
  const std::vector<int> labels = labelsWhere(s.mesh, [&](const Eigen::Vector3d& p) {
    return latOf(p) >= 20 * kDeg && latOf(p) <= 40 * kDeg && lonOf(p) >= 30 * kDeg && lonOf(p) <= 330 * kDeg;
  });
  double msPer10k = 0;
  const GyralLines lines = linesOf(s.mesh, labels, &msPer10k);
  ASSERT_GT(lines.symmetry.size(), 10u);
  const Polyline3 line = positionsOf(lines.symmetry, s.mesh.vertices);
  std::vector<double> err;
  for (const auto& p : line) err.push_back(R * std::abs(latOf(p) - 30 * kDeg));
  const double p95 = percentile(err, 0.95), worst = percentile(err, 1.0);
  // The ends: the middles of the two meridian cuts.
  const double lon0 = std::min(lonOf(line.front()), lonOf(line.back()));
  const double lon1 = std::max(lonOf(line.front()), lonOf(line.back()));
  const double rc = R * std::cos(30 * kDeg);
  std::printf("sphere band: %d vertices, crest error p50 %.3f p95 %.3f max %.3f mm; ends %.2f / %.2f mm inside the "
              "cuts, latitude error %.2f / %.2f mm; width %.1f mm (true %.1f), length %.1f (true %.1f); "
              "refined %d; ribs %zu; %.0f ms per 10k vertices\n",
              lines.regionVertices, percentile(err, 0.5), p95, worst, rc * (lon0 - 30 * kDeg),
              rc * (330 * kDeg - lon1), R * std::abs(latOf(line.front()) - 30 * kDeg),
              R * std::abs(latOf(line.back()) - 30 * kDeg), lines.widthMm, R * 20 * kDeg, lines.lengthMm,
              rc * 300 * kDeg, lines.endsRefined, lines.ribs.size(), msPer10k);
  EXPECT_LE(p95, 1.0);
  EXPECT_LE(worst, 2.0);
  EXPECT_LT(rc * (lon0 - 30 * kDeg), 2.0);  // the border lies up to an edge inside the labelled range
  EXPECT_LT(rc * (330 * kDeg - lon1), 2.0);
  EXPECT_LT(R * std::abs(latOf(line.front()) - 30 * kDeg), 1.5);
  EXPECT_LT(R * std::abs(latOf(line.back()) - 30 * kDeg), 1.5);
  EXPECT_TRUE(lines.ribs.empty());  // the parallel turns by 300 sin(30 deg) = 150 degrees, evenly: 13 per 16 mm
}

// A polar cap of a sphere (colatitude < 25 degrees), gyrus 1, inside gyrus 2 all round: its crest is the pole,
// and any zero set between two halves of its border is a diameter running from gyrus 2 back to gyrus 2.  The
// same cap with the non-neocortex (0) around it, as where a gyrus ends in a cut, keeps its line.
TEST(GyralLines, DomeInsideOneNeighbourHasNoLine) {
  const double R = 40;
  const test::TestSurface s = test::sphereSurface(R, 60);
  auto capLabels = [&](int around) {
    std::vector<int> labels(s.mesh.vertices.size(), around);
    for (size_t v = 0; v < labels.size(); ++v)
      if (s.mesh.vertices[v].z() > R * std::cos(25 * kDeg)) labels[v] = 1;
    return labels;
  };
  const GyralLines dome = linesOf(s.mesh, capLabels(2));
  const GyralLines cut = linesOf(s.mesh, capLabels(0));
  std::printf("dome: inside gyrus 2 %s, line %zu points; inside the non-neocortex %s, line %zu points, %.1f mm\n",
              dome.dome ? "a dome" : "not a dome", dome.symmetry.size(), cut.dome ? "a dome" : "not a dome",
              cut.symmetry.size(), cut.lengthMm);
  EXPECT_TRUE(dome.dome);
  EXPECT_TRUE(dome.symmetry.empty());
  EXPECT_TRUE(dome.ribs.empty());
  EXPECT_GT(dome.widthMm, 0);
  EXPECT_FALSE(cut.dome);
  EXPECT_GT(cut.symmetry.size(), 10u);
}

// A flat arc band (radii 20 and 30 mm, 270 degrees) curves evenly: its crest, the circle of radius 25, turns by
// 16 / 25 rad = 37 degrees over the 16 mm window everywhere (above the 30-degree threshold), but nowhere more than
// elsewhere (a bend must exceed the median turning by 10 degrees), so it has no bend to cut.
TEST(GyralLines, EvenlyCurvingArcHasNoRib) {
  const test::TestSurface s = test::heightFieldSurface([](double, double) { return 0.0; }, -35, 35, -35, 35, 140, 140, 0.4, 5);
  const std::vector<int> labels = labelsWhere(s.mesh, [&](const Eigen::Vector3d& p) {
    const double r = std::hypot(p.x(), p.y()), a = std::atan2(p.y(), p.x());
    return r >= 20 && r <= 30 && a >= -135 * kDeg && a <= 135 * kDeg;
  });
  const GyralLines lines = linesOf(s.mesh, labels);
  ASSERT_GT(lines.symmetry.size(), 10u);
  const Polyline3 line = positionsOf(lines.symmetry, s.mesh.vertices);
  std::vector<double> err;
  for (const auto& p : line) err.push_back(std::abs(std::hypot(p.x(), p.y()) - 25));
  std::printf("arc band: crest error p50 %.3f p95 %.3f mm, length %.1f mm (true %.1f), ribs %zu\n", percentile(err, 0.5),
              percentile(err, 0.95), lines.lengthMm, 25 * 270 * kDeg, lines.ribs.size());
  EXPECT_LE(percentile(err, 0.95), 1.0);
  EXPECT_TRUE(lines.ribs.empty());
}

// z = A cos(2 pi x / L): fundi at x = +-L/2, crest x = 0; gyrus y in [0, 60].
TEST(GyralLines, FoldedStripCrestAndNoRib) {
  const double A = 4, L = 16;
  const test::TestSurface s = test::heightFieldSurface(
      [=](double x, double) { return A * std::cos(2 * M_PI * x / L); }, -16, 16, -6, 66, 44, 90, 0.4, 12);
  const std::vector<int> labels = labelsWhere(s.mesh, [&](const Eigen::Vector3d& p) {
    return std::abs(p.x()) <= L / 2 && p.y() >= 0 && p.y() <= 60;
  });
  const GyralLines lines = linesOf(s.mesh, labels);
  ASSERT_GT(lines.symmetry.size(), 10u);
  const Polyline3 line = positionsOf(lines.symmetry, s.mesh.vertices);
  std::vector<double> err;
  for (const auto& p : line) err.push_back(std::abs(p.x()));
  const double y0 = std::min(line.front().y(), line.back().y()), y1 = std::max(line.front().y(), line.back().y());
  std::printf("folded strip: crest error p50 %.3f p95 %.3f max %.3f mm; ends at y %.2f, %.2f (cuts 0, 60), x %.2f, "
              "%.2f; ribs %zu\n",
              percentile(err, 0.5), percentile(err, 0.95), percentile(err, 1.0), y0, y1, line.front().x(),
              line.back().x(), lines.ribs.size());
  EXPECT_LE(percentile(err, 0.95), 1.0);
  EXPECT_LT(y0, 1.5);
  EXPECT_GT(y1, 58.5);
  EXPECT_LT(std::abs(line.front().x()), 1.0);
  EXPECT_LT(std::abs(line.back().x()), 1.0);
  EXPECT_TRUE(lines.ribs.empty());
}

// An island of another label on the crest (radius 2 mm at y = 30): the
// region takes it in, and the crest runs over it from end to end.
TEST(GyralLines, IslandOnTheCrestIsTracedOver) {
  const double A = 4, L = 16;
  const test::TestSurface s = test::heightFieldSurface(
      [=](double x, double) { return A * std::cos(2 * M_PI * x / L); }, -16, 16, -6, 66, 44, 90, 0.4, 12);
  std::vector<int> labels = labelsWhere(s.mesh, [&](const Eigen::Vector3d& p) {
    return std::abs(p.x()) <= L / 2 && p.y() >= 0 && p.y() <= 60;
  });
  int island = 0;
  for (size_t v = 0; v < labels.size(); ++v)
    if (std::hypot(s.mesh.vertices[v].x(), s.mesh.vertices[v].y() - 30) < 2) labels[v] = 2, ++island;
  const GyralLines lines = linesOf(s.mesh, labels);
  const Polyline3 line = positionsOf(lines.symmetry, s.mesh.vertices);
  ASSERT_GT(line.size(), 10u);
  std::vector<double> err;
  for (const auto& p : line) err.push_back(std::abs(p.x()));
  const double y0 = std::min(line.front().y(), line.back().y()), y1 = std::max(line.front().y(), line.back().y());
  std::printf("island: %d of %d island vertices taken in, holes left %d; crest p95 %.3f mm, ends at y %.2f, %.2f\n",
              lines.islandVertices, island, lines.holeCount, percentile(err, 0.95), y0, y1);
  EXPECT_EQ(lines.islandVertices, island);
  EXPECT_LE(percentile(err, 0.95), 1.0);
  EXPECT_LT(y0, 1.5);
  EXPECT_GT(y1, 58.5);
}

// Two arms of width 10 meeting at a right angle: the crest runs along the
// arms' middles (y = 5, x = 5) and rounds the corner through (5.86, 5.86)
// (equidistant from the inner corner and the outer sides); the rib is the
// corner's bisector, from the outer corner (0, 0) to the inner one (10, 10).
TEST(GyralLines, LStripHasOneRibAtTheCorner) {
  const double W = 10;
  const test::TestSurface s = test::heightFieldSurface([](double, double) { return 0.0; }, -6, 46, -6, 46, 70, 70,
                                                       0.4, 13);
  const std::vector<int> labels = labelsWhere(s.mesh, [&](const Eigen::Vector3d& p) {
    const bool inX = p.x() >= 0 && p.x() <= 40 && p.y() >= 0 && p.y() <= W;
    const bool inY = p.x() >= 0 && p.x() <= W && p.y() >= 0 && p.y() <= 40;
    return inX || inY;
  });
  const GyralLines lines = linesOf(s.mesh, labels);
  ASSERT_GT(lines.symmetry.size(), 10u);
  const Polyline3 line = positionsOf(lines.symmetry, s.mesh.vertices);
  std::vector<double> err;
  for (const auto& p : line) {
    if (p.x() >= W) err.push_back(std::abs(p.y() - W / 2));
    else if (p.y() >= W) err.push_back(std::abs(p.x() - W / 2));
  }
  ASSERT_EQ(lines.ribs.size(), 1u);
  const GyralRibLine& rib = lines.ribs[0];
  const Polyline3 ribLine = positionsOf(rib.line, s.mesh.vertices);
  const Eigen::Vector3d corner(0.586 * W, 0.586 * W, 0);
  const Eigen::Vector3d ribDir = (ribLine.back() - ribLine.front()).normalized();
  const double crossing = std::acos(std::abs(ribDir.dot(tangentNear(line, rib.at)))) / kDeg;
  const double e0 = std::min(ribLine.front().head<2>().norm(), ribLine.back().head<2>().norm());
  const double e1 = std::min((ribLine.front() - Eigen::Vector3d(W, W, 0)).norm(),
                             (ribLine.back() - Eigen::Vector3d(W, W, 0)).norm());
  if (std::getenv("BF_DEBUG_LINES"))
    for (const auto& p : line) std::printf("L %.2f %.2f\n", p.x(), p.y());
  std::printf("L strip: arm crest error p95 %.3f mm; rib bend %.1f deg (true 90) at %.2f mm from the crest's corner, "
              "crossing the line at %.1f deg; rib ends %.2f / %.2f mm from the outer / inner corners\n",
              percentile(err, 0.95), rib.bendDeg, (rib.at - corner).norm(), crossing, e0, e1);
  EXPECT_LE(percentile(err, 0.95), 1.0);
  EXPECT_NEAR(rib.bendDeg, 90, 5);
  EXPECT_LT((rib.at - corner).norm(), 1.5);
  EXPECT_GT(crossing, 80);
  EXPECT_LT(e0, 1.5);
  EXPECT_LT(e1, 1.5);
}

// The points within 5 mm of the polyline (0,0) -> (40,0) -> 40 + 30 (cos 60, sin 60):
// a strip bent by 60 degrees with rounded ends.
TEST(GyralLines, StripBentBySixtyDegreesHasOneRib) {
  const Eigen::Vector2d a(0, 0), b(40, 0), c = b + 30 * Eigen::Vector2d(std::cos(60 * kDeg), std::sin(60 * kDeg));
  // The crest runs on to the tips of the rounded ends.
  const Eigen::Vector2d tipA = a - 5 * (b - a).normalized(), tipC = c + 5 * (c - b).normalized();
  auto segmentDistance = [](const Eigen::Vector2d& p, const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
    const double t = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    return (p - (u + t * (v - u))).norm();
  };
  const test::TestSurface s = test::heightFieldSurface([](double, double) { return 0.0; }, -8, 63, -8, 40, 95, 64,
                                                       0.4, 14);
  const std::vector<int> labels = labelsWhere(s.mesh, [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d q = p.head<2>();
    return std::min(segmentDistance(q, a, b), segmentDistance(q, b, c)) <= 5;
  });
  const GyralLines lines = linesOf(s.mesh, labels);
  const Polyline3 line = positionsOf(lines.symmetry, s.mesh.vertices);
  std::vector<double> err;
  for (const auto& p : line)
    if ((p.head<2>() - b).norm() > 10)
      err.push_back(std::min(segmentDistance(p.head<2>(), tipA, b), segmentDistance(p.head<2>(), b, tipC)));
  ASSERT_EQ(lines.ribs.size(), 1u);
  if (std::getenv("BF_DEBUG_LINES"))
    for (const auto& p : line) std::printf("B %.2f %.2f\n", p.x(), p.y());
  std::printf("bent strip: crest error p95 %.3f mm (away from the bend); rib bend %.1f deg (true 60) at %.2f mm from "
              "the bend; ends %.2f / %.2f mm from the tips\n",
              percentile(err, 0.95), lines.ribs[0].bendDeg, (lines.ribs[0].at.head<2>() - b).norm(),
              std::min((line.front().head<2>() - tipA).norm(), (line.back().head<2>() - tipA).norm()),
              std::min((line.front().head<2>() - tipC).norm(), (line.back().head<2>() - tipC).norm()));
  EXPECT_LE(percentile(err, 0.95), 1.0);
  EXPECT_NEAR(lines.ribs[0].bendDeg, 60, 4);
  EXPECT_LT((lines.ribs[0].at.head<2>() - b).norm(), 3.0);
}

// A height field over a sheared grid split along the long diagonal of each
// cell, with no Delaunay flips: every triangle has an angle of ~120 degrees,
// every diagonal edge a negative cotangent weight, as on a white surface
// reconstructed from sections (Colin27: 8 % of the edges).  Shear s h along
// x per row of height h; vertices jittered by up to jitter h.
test::TestSurface shearedHeightField(const std::function<double(double, double)>& f, double x0, double y0, int nx,
                                     int ny, double h, double shear, double jitter = 0.25, unsigned seed = 15) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-jitter * h, jitter * h);
  test::TestSurface s;
  s.implicit = [=](const Eigen::Vector3d& p) { return p.z() - f(p.x(), p.y()); };
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = x0 + h * i + shear * h * (j % 2) + U(rng), y = y0 + h * j + U(rng);
      s.mesh.vertices.push_back(Eigen::Vector3d(x, y, f(x, y)));
    }
  auto index = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
      // Rows alternate their offset, so the long diagonal alternates too.
      if (j % 2 == 1) s.mesh.triangles.push_back({a, b, d}), s.mesh.triangles.push_back({b, c, d});
      else s.mesh.triangles.push_back({a, b, c}), s.mesh.triangles.push_back({a, c, d});
    }
  test::orientByImplicit(s.mesh, s.implicit);
  s.clean = s.mesh.vertices;
  return s;
}

// A long fold (crest x = 0, fundi x = +-8, y in [0, 150]) meshed with obtuse
// triangles: the heat method's far field must hold over the whole gyrus
// (heat_geodesics.h), else the double sweep and the two sides are wrong and
// the line does not run from one end to the other.
TEST(GyralLines, LongFoldOnObtuseTrianglesSpansTheGyrus) {
  const double A = 4, L = 16, length = 150;
  const test::TestSurface s =
      shearedHeightField([=](double x, double) { return A * std::cos(2 * M_PI * x / L); }, -12, -4, 60, 395, 0.4, 0.8);
  int obtuse = 0;
  for (const auto& t : s.mesh.triangles)
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d u = s.mesh.vertices[t[(c + 1) % 3]] - s.mesh.vertices[t[c]],
                            w = s.mesh.vertices[t[(c + 2) % 3]] - s.mesh.vertices[t[c]];
      obtuse += u.dot(w) < 0;
    }
  const std::vector<int> labels = labelsWhere(s.mesh, [&](const Eigen::Vector3d& p) {
    return std::abs(p.x()) <= L / 2 && p.y() >= 0 && p.y() <= length;
  });
  const GyralLines lines = linesOf(s.mesh, labels);
  ASSERT_GT(lines.symmetry.size(), 10u);
  const Polyline3 line = positionsOf(lines.symmetry, s.mesh.vertices);
  std::vector<double> err;
  for (const auto& p : line) err.push_back(std::abs(p.x()));
  const double y0 = std::min(line.front().y(), line.back().y()), y1 = std::max(line.front().y(), line.back().y());
  std::printf("long fold on obtuse triangles (%d of %zu): crest error p50 %.3f p95 %.3f mm; ends at y %.2f, %.2f "
              "(cuts 0, %.0f); length %.1f; ribs %zu\n",
              obtuse, s.mesh.triangles.size(), percentile(err, 0.5), percentile(err, 0.95), y0, y1, length,
              lines.lengthMm, lines.ribs.size());
  EXPECT_LE(percentile(err, 0.95), 1.0);
  EXPECT_LT(y0, 1.5);
  EXPECT_GT(y1, length - 1.5);
  EXPECT_TRUE(lines.ribs.empty());
}

// The folded strip (crest x = 0, y in [0, 80]) with a narrow appendage of
// the label along the fundus x = 8, from y = 20 down to y = -40 (2 mm wide):
// the border's farthest pair is the appendage's tip and the far end, and a
// line between them runs down the appendage.  The ends are those of the
// gyrus's body: the middles of the cuts y = 0 and y = 80.
TEST(GyralLines, NarrowAppendageDoesNotTakeAnEnd) {
  const double A = 4, L = 16;
  const test::TestSurface s = test::heightFieldSurface(
      [=](double x, double) { return A * std::cos(2 * M_PI * x / L); }, -16, 16, -46, 86, 80, 330, 0.4, 16);
  const std::vector<int> labels = labelsWhere(s.mesh, [&](const Eigen::Vector3d& p) {
    const bool body = std::abs(p.x()) <= L / 2 && p.y() >= 0 && p.y() <= 80;
    const bool appendage = p.x() >= L / 2 - 0.5 && p.x() <= L / 2 + 1.5 && p.y() >= -40 && p.y() <= 20;
    return body || appendage;
  });
  const GyralLines lines = linesOf(s.mesh, labels);
  ASSERT_GT(lines.symmetry.size(), 10u);
  const Polyline3 line = positionsOf(lines.symmetry, s.mesh.vertices);
  std::vector<double> err;
  for (const auto& p : line) err.push_back(std::abs(p.x()));
  const Eigen::Vector3d& lo = line.front().y() < line.back().y() ? line.front() : line.back();
  const Eigen::Vector3d& hi = line.front().y() < line.back().y() ? line.back() : line.front();
  std::printf("appendage: crest error p50 %.3f p95 %.3f mm; ends at (%.2f, %.2f), (%.2f, %.2f) (true (0, 0), (0, 80)); "
              "ribs %zu\n",
              percentile(err, 0.5), percentile(err, 0.95), lo.x(), lo.y(), hi.x(), hi.y(), lines.ribs.size());
  EXPECT_LE(percentile(err, 0.95), 1.0);
  EXPECT_LT((lo - Eigen::Vector3d(0, 0, A)).head<2>().norm(), 1.5);
  EXPECT_LT((hi - Eigen::Vector3d(0, 80, A)).head<2>().norm(), 1.5);
  EXPECT_TRUE(lines.ribs.empty());
}

// A straight gyrus crossed by three deep, narrow secondary folds (transverse
// sulci): z = A cos(2 pi x / L) - D sum_k exp(-((y - y_k) / sigma)^2), the
// crest x = 0 by symmetry, straight in plan, running down each fold's walls
// (up to 74 degrees steep) and up again.  No rib: the gyrus does not bend.
// On a wall the line's tangent is nearly along the surface's mean normal, and
// its projection onto the plane the turning is measured in points anywhere.
TEST(GyralLines, DeepSecondaryFoldsAcrossTheCrestAreNoBends) {
  const double A = 4, L = 16, D = 10, sigma = 2.5, length = 100;
  auto height = [=](double x, double y) {
    double z = A * std::cos(2 * M_PI * x / L);
    for (double yk : {25.0, 50.0, 75.0}) z -= D * std::exp(-std::pow((y - yk) / sigma, 2));
    return z;
  };
  const test::TestSurface s = test::heightFieldSurface(height, -16, 16, -6, length + 6, 80, 400, 0.4, 17);
  const std::vector<int> labels = labelsWhere(s.mesh, [&](const Eigen::Vector3d& p) {
    return std::abs(p.x()) <= L / 2 && p.y() >= 0 && p.y() <= length;
  });
  const GyralLines lines = linesOf(s.mesh, labels);
  ASSERT_GT(lines.symmetry.size(), 10u);
  const Polyline3 line = positionsOf(lines.symmetry, s.mesh.vertices);
  std::vector<double> err;
  for (const auto& p : line) err.push_back(std::abs(p.x()));
  const double y0 = std::min(line.front().y(), line.back().y()), y1 = std::max(line.front().y(), line.back().y());
  std::printf("deep secondary folds: crest error p50 %.3f p95 %.3f mm; ends at y %.2f, %.2f (cuts 0, %.0f); ribs %zu",
              percentile(err, 0.5), percentile(err, 0.95), y0, y1, length, lines.ribs.size());
  for (const auto& rib : lines.ribs) std::printf(" %.0f@%.0f", rib.bendDeg, rib.atMm);
  std::printf("\n");
  EXPECT_LE(percentile(err, 0.95), 1.0);
  EXPECT_LT(y0, 1.5);
  EXPECT_GT(y1, length - 1.5);
  EXPECT_TRUE(lines.ribs.empty());
}

TEST(GyralLines, MissingGyrusIsAnError) {
  const test::TestSurface s = test::heightFieldSurface([](double, double) { return 0.0; }, 0, 10, 0, 10, 10, 10);
  const std::vector<int> labels(s.mesh.vertices.size(), 0);
  Result<GyralLines> r = gyralLines(s.mesh, buildMeshAdjacency(s.mesh), labels, 3, {});
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("gyrus 3"), std::string::npos) << r.message();
}

}  // namespace
}  // namespace bf
