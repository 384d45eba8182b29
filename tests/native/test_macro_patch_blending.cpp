// Tests of bf::blendPatches / bf::measureSeams (shared/macro/patch_blending.cpp)
// on patches fitted separately, with noise, to analytic surfaces split into
// quads: a height field over a 3x3 grid of squares (every corner regular),
// three quads around a point of a sphere (a valence-3 corner) and a whole
// cube-sphere (eight valence-3 corners).  The raw seams have gaps and kinks;
// blended ones must close, agree in normals, and stay near the surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

#include "macro/patch_blending.h"
#include "scipy_peer.h"  // TestNoise
#include "splines/grid_surface_fit.h"

namespace {

using bf::test::TestNoise;
using Eigen::Vector3d;

// Quads on vertex ids, corners in the patch order S(0,0), S(1,0), S(1,1),
// S(0,1) and counter-clockwise seen from outside.
struct QuadMesh {
  std::vector<Vector3d> vertices;  // in the domain of `surface`
  std::vector<std::array<int, 4>> quads;
  std::function<Vector3d(const Vector3d&)> surface;  // domain point -> point on the analytic surface
  std::function<double(const Vector3d&)> distance;   // distance of a point to the analytic surface
};

bf::PatchLayout layoutOf(const QuadMesh& mesh) {
  bf::PatchLayout layout;
  const int m = static_cast<int>(mesh.quads.size());
  std::map<std::pair<int, int>, std::pair<int, int>> sideOf;  // directed edge -> (patch, side)
  for (int p = 0; p < m; ++p)
    for (int i = 0; i < 4; ++i) sideOf[{mesh.quads[p][i], mesh.quads[p][(i + 1) % 4]}] = {p, i};
  layout.neighbour.assign(m, {-1, -1, -1, -1});
  layout.neighbourSide.assign(m, {-1, -1, -1, -1});
  layout.corner = mesh.quads;
  for (int p = 0; p < m; ++p)
    for (int i = 0; i < 4; ++i) {
      auto it = sideOf.find({mesh.quads[p][(i + 1) % 4], mesh.quads[p][i]});
      if (it == sideOf.end()) continue;
      layout.neighbour[p][i] = it->second.first;
      layout.neighbourSide[p][i] = it->second.second;
    }
  for (const Vector3d& v : mesh.vertices) layout.cornerPositions.push_back(mesh.surface(v));
  return layout;
}

Vector3d bilinear(const QuadMesh& mesh, int p, double u, double v) {
  const auto& q = mesh.quads[p];
  return (1 - u) * (1 - v) * mesh.vertices[q[0]] + u * (1 - v) * mesh.vertices[q[1]] +
         u * v * mesh.vertices[q[2]] + (1 - u) * v * mesh.vertices[q[3]];
}

std::vector<double> uniform(int n) {
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(i / (n - 1.0));
  return x;
}

// Each quad fitted on its own: samples with uniform noise of +-sigma per
// coordinate, smoothing S = the expected noise energy, `interior` uniform
// knots in both directions (shared by neighbours, as the layout requires).
std::vector<bf::BSplineSurface> fitPatches(const QuadMesh& mesh, double sigma, unsigned seed,
                                           int interior = 2) {
  const std::vector<double> u = uniform(4 * interior + 5);
  std::vector<double> knots;
  for (int i = 1; i <= interior; ++i) knots.push_back(i / (interior + 1.0));
  TestNoise rng(seed);
  std::vector<bf::BSplineSurface> patches;
  for (size_t p = 0; p < mesh.quads.size(); ++p) {
    std::vector<double> values;
    for (double a : u)
      for (double b : u) {
        const Vector3d x = mesh.surface(bilinear(mesh, static_cast<int>(p), a, b));
        for (int d = 0; d < 3; ++d) values.push_back(x[d] + sigma * rng.next());
      }
    bf::GridSurfaceFitOptions o;
    o.smoothing = values.size() * sigma * sigma / 3.0;
    auto fit = bf::fitGridSurfaceOnKnots(u, u, values, 3, o, knots, knots);
    EXPECT_TRUE(fit) << fit.message();
    patches.push_back(*fit);
  }
  return patches;
}

double maxDistance(const QuadMesh& mesh, const std::vector<bf::BSplineSurface>& patches) {
  double d = 0.0;
  for (const auto& s : patches)
    for (double a : uniform(21))
      for (double b : uniform(21)) d = std::max(d, mesh.distance(bf::evaluateSurface(s, a, b)));
  return d;
}

// Interior knots per direction on the sphere patches (each spans ~50 degrees
// of arc): what is approximate at valence-3 corners spans five knot intervals.
constexpr int kSphereKnots = 5;

// Height field z = f(x, y) over 3 x 3 squares of 20 mm; the quads' corner
// lists are rotated differently so that every side pairing occurs.
QuadMesh heightField() {
  QuadMesh mesh;
  auto f = [](double x, double y) { return 6.0 * std::sin(x / 15.0) * std::cos(y / 11.0) + 0.01 * x * y; };
  mesh.surface = [f](const Vector3d& p) { return Vector3d(p.x(), p.y(), f(p.x(), p.y())); };
  // Vertical distance: a bound on the true distance, fine for a test bound.
  mesh.distance = [f](const Vector3d& p) { return std::abs(p.z() - f(p.x(), p.y())); };
  for (int a = 0; a <= 3; ++a)
    for (int b = 0; b <= 3; ++b) mesh.vertices.push_back(Vector3d(20.0 * a, 20.0 * b, 0.0));
  auto id = [](int a, int b) { return a * 4 + b; };
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      std::array<int, 4> q = {id(a, b), id(a + 1, b), id(a + 1, b + 1), id(a, b + 1)};
      std::rotate(q.begin(), q.begin() + (a + 2 * b) % 4, q.end());
      mesh.quads.push_back(q);
    }
  return mesh;
}

// The cube [-1,1]^3 with 2 x 2 quads per face, projected onto a sphere of
// radius 60 mm: face centres and edge midpoints have valence 4, the eight
// cube corners valence 3.
QuadMesh cubeSphere() {
  QuadMesh mesh;
  const double radius = 60.0;
  mesh.surface = [radius](const Vector3d& p) -> Vector3d { return radius * p.normalized(); };
  mesh.distance = [radius](const Vector3d& p) { return std::abs(p.norm() - radius); };
  std::map<std::array<int, 3>, int> ids;
  auto vertex = [&](const Eigen::Vector3i& g) {
    auto [it, added] =
        ids.emplace(std::array<int, 3>{g[0], g[1], g[2]}, static_cast<int>(mesh.vertices.size()));
    if (added) mesh.vertices.push_back(g.cast<double>());
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side : {-1, 1}) {
      Eigen::Vector3i n = Eigen::Vector3i::Zero(), e1 = n, e2 = n;
      n[axis] = side;
      e1[(axis + 1) % 3] = 1;
      e2[(axis + 2) % 3] = 1;
      if (side < 0) std::swap(e1, e2);  // keep e1 x e2 = outward normal
      for (int a = -1; a < 1; ++a)
        for (int b = -1; b < 1; ++b) {
          std::array<int, 4> q = {vertex(n + a * e1 + b * e2), vertex(n + (a + 1) * e1 + b * e2),
                                  vertex(n + (a + 1) * e1 + (b + 1) * e2), vertex(n + a * e1 + (b + 1) * e2)};
          std::rotate(q.begin(), q.begin() + (mesh.quads.size() % 4), q.end());
          mesh.quads.push_back(q);
        }
    }
  return mesh;
}

// The three quads of the cube-sphere around the cube corner (1, 1, 1).
QuadMesh threeQuadsAroundAPoint() {
  QuadMesh all = cubeSphere(), mesh = all;
  mesh.quads.clear();
  for (const auto& q : all.quads)
    for (int v : q)
      if (all.vertices[v] == Vector3d(1, 1, 1)) mesh.quads.push_back(q);
  return mesh;
}

// Normal angles (degrees) along patch a's side i at the given tau.
std::vector<double> seamAngles(const std::vector<bf::BSplineSurface>& patches, const bf::PatchLayout& layout,
                               int a, int i, const std::vector<double>& taus) {
  auto param = [](int side, double t) {
    switch (side) {
      case 0:
        return Eigen::Vector2d(t, 0);
      case 1:
        return Eigen::Vector2d(1, t);
      case 2:
        return Eigen::Vector2d(1 - t, 1);
      default:
        return Eigen::Vector2d(0, 1 - t);
    }
  };
  auto normal = [](const bf::BSplineSurface& s, Eigen::Vector2d x) {
    Vector3d su = bf::evaluateSurface(s, x[0], x[1], 1, 0), sv = bf::evaluateSurface(s, x[0], x[1], 0, 1);
    return Vector3d(su.cross(sv).normalized());
  };
  std::vector<double> out;
  const int b = layout.neighbour[a][i], j = layout.neighbourSide[a][i];
  for (double t : taus) {
    const Vector3d na = normal(patches[a], param(i, t)), nb = normal(patches[b], param(j, 1 - t));
    out.push_back(std::atan2(na.cross(nb).norm(), na.dot(nb)) * 180.0 / M_PI);
  }
  return out;
}

void print(const char* what, const bf::SeamStats& s, double distance) {
  std::printf("%-34s gap max %.3g mm, angle p95 %.3g deg, max %.3g deg (%d samples), distance %.3g mm\n",
              what, s.gapMaxMm, s.angleP95Deg, s.angleMaxDeg, s.samples, distance);
}

TEST(MacroPatchBlending, HeightFieldGridBecomesGC1Exactly) {
  const QuadMesh mesh = heightField();
  const bf::PatchLayout layout = layoutOf(mesh);
  std::vector<bf::BSplineSurface> patches = fitPatches(mesh, 0.05, 11);
  const bf::SeamStats before = bf::measureSeams(patches, layout);
  const double distanceBefore = maxDistance(mesh, patches);
  print("height field, raw", before, distanceBefore);
  EXPECT_GT(before.gapMaxMm, 1e-3);
  EXPECT_GT(before.angleMaxDeg, 0.01);
  ASSERT_TRUE(bf::blendPatches(patches, layout).isOk());
  const bf::SeamStats after = bf::measureSeams(patches, layout);
  const double distanceAfter = maxDistance(mesh, patches);
  print("height field, blended", after, distanceAfter);
  EXPECT_EQ(after.samples, 12 * 33);
  EXPECT_LE(after.gapMaxMm, 1e-9);
  // Every corner is regular (inner valence 4, border valence <= 2): exact up to rounding.
  EXPECT_LE(after.angleMaxDeg, 1e-6);
  EXPECT_LE(distanceAfter, 0.08);
  // Corners sit on the layout positions.
  for (size_t p = 0; p < patches.size(); ++p)
    for (int c = 0; c < 4; ++c) {
      const double u = (c == 1 || c == 2) ? 1.0 : 0.0, v = c >= 2 ? 1.0 : 0.0;
      EXPECT_LT((bf::evaluateSurface(patches[p], u, v) - layout.cornerPositions[layout.corner[p][c]]).norm(),
                1e-12);
    }
}

// Three quads around a point: a valence-3 corner inside, valence-2 corners on the border.
TEST(MacroPatchBlending, ThreeQuadsAroundAPoint) {
  const QuadMesh mesh = threeQuadsAroundAPoint();
  ASSERT_EQ(mesh.quads.size(), 3u);
  const bf::PatchLayout layout = layoutOf(mesh);
  std::vector<bf::BSplineSurface> patches = fitPatches(mesh, 0.05, 12, kSphereKnots);
  const bf::SeamStats before = bf::measureSeams(patches, layout);
  print("three quads, raw", before, maxDistance(mesh, patches));
  EXPECT_GT(before.gapMaxMm, 1e-3);
  ASSERT_TRUE(bf::blendPatches(patches, layout).isOk());
  const bf::SeamStats after = bf::measureSeams(patches, layout);
  const double distance = maxDistance(mesh, patches);
  print("three quads, blended", after, distance);
  EXPECT_EQ(after.samples, 3 * 33);
  EXPECT_LE(after.gapMaxMm, 1e-9);
  EXPECT_LE(after.angleP95Deg, 1.0);
  EXPECT_LE(after.angleMaxDeg, 1.0);
  EXPECT_LE(distance, 0.08);
  // The seams run from the valence-3 corner to a border corner: exact at the
  // corner point itself (mean tangent plane) and beyond the corner block and
  // the tapered coefficients after it, five knot intervals (tau > 5/6 from
  // the valence-3 end with 5 interior knots).
  double nearCorner = 0.0, beyond = 0.0;
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < 4; ++i) {
      if (layout.neighbour[a][i] < a) continue;
      const bool startsThere = mesh.vertices[mesh.quads[a][i]] == Vector3d(1, 1, 1);
      std::vector<double> taus = {0.0, 0.84, 0.9, 0.95, 1.0};  // distances from the valence-3 corner
      if (!startsThere)
        for (double& t : taus) t = 1.0 - t;
      const std::vector<double> angles = seamAngles(patches, layout, a, i, taus);
      nearCorner = std::max(nearCorner, angles[0]);
      for (size_t k = 1; k < angles.size(); ++k) beyond = std::max(beyond, angles[k]);
    }
  std::printf("three quads: angle at the valence-3 corner %.3g deg, beyond 5/6 of the seam %.3g deg\n",
              nearCorner, beyond);
  EXPECT_LE(nearCorner, 1e-6);
  EXPECT_LE(beyond, 1e-6);
}

// A closed cube-sphere: 24 patches, 8 valence-3 corners, 18 valence-4 corners.
TEST(MacroPatchBlending, CubeSphereWithValenceThreeCorners) {
  const QuadMesh mesh = cubeSphere();
  ASSERT_EQ(mesh.quads.size(), 24u);
  const bf::PatchLayout layout = layoutOf(mesh);
  for (const auto& n : layout.neighbour)
    for (int q : n) ASSERT_GE(q, 0);  // closed
  std::vector<bf::BSplineSurface> patches = fitPatches(mesh, 0.05, 13, kSphereKnots);
  const bf::SeamStats before = bf::measureSeams(patches, layout);
  print("cube-sphere, raw", before, maxDistance(mesh, patches));
  EXPECT_GT(before.gapMaxMm, 1e-3);
  EXPECT_GT(before.angleMaxDeg, 0.01);
  ASSERT_TRUE(bf::blendPatches(patches, layout).isOk());
  const bf::SeamStats after = bf::measureSeams(patches, layout);
  const double distance = maxDistance(mesh, patches);
  print("cube-sphere, blended", after, distance);
  EXPECT_EQ(after.samples, 48 * 33);
  EXPECT_LE(after.gapMaxMm, 1e-9);
  EXPECT_LE(after.angleP95Deg, 1.0);
  EXPECT_LE(distance, 0.08);
  // Seams between two valence-4 corners (face centre - edge midpoint) are exact.
  bf::PatchLayout regular = layout;
  auto cubeCorner = [&](int id) { return mesh.vertices[id].cwiseAbs() == Vector3d(1, 1, 1); };
  for (int p = 0; p < 24; ++p)
    for (int i = 0; i < 4; ++i)
      if (cubeCorner(mesh.quads[p][i]) || cubeCorner(mesh.quads[p][(i + 1) % 4]))
        regular.neighbour[p][i] = regular.neighbourSide[p][i] = -1;
  const bf::SeamStats exact = bf::measureSeams(patches, regular);
  print("cube-sphere, regular seams", exact, distance);
  EXPECT_EQ(exact.samples, 24 * 33);
  EXPECT_LE(exact.angleMaxDeg, 1e-6);
}

TEST(MacroPatchBlending, RefusesInconsistentInput) {
  const QuadMesh mesh = heightField();
  const bf::PatchLayout layout = layoutOf(mesh);
  const std::vector<bf::BSplineSurface> fitted = fitPatches(mesh, 0.05, 14);
  auto refuse = [&](std::vector<bf::BSplineSurface> patches, const bf::PatchLayout& l, const char* part) {
    const std::vector<bf::BSplineSurface> copy = patches;
    bf::Status st = bf::blendPatches(patches, l);
    EXPECT_FALSE(st.isOk()) << part;
    EXPECT_NE(st.message().find(part), std::string::npos) << st.message();
    for (size_t p = 0; p < patches.size(); ++p) EXPECT_EQ(patches[p].coefficients, copy[p].coefficients);
    return st.message();
  };
  {  // mismatched knots: patch 4 (the centre) with a moved interior knot in u
    std::vector<bf::BSplineSurface> patches = fitted;
    patches[4].knotsU[4] = 0.3;
    std::printf("%s\n", refuse(patches, layout, "the knots along the shared side differ").c_str());
  }
  {  // asymmetric neighbour relation
    bf::PatchLayout l = layout;
    const int q = l.neighbour[4][0], j = l.neighbourSide[4][0];
    l.neighbourSide[q][j] = (l.neighbourSide[q][j] + 1) % 4;
    std::printf("%s\n", refuse(fitted, l, "the relation must be symmetric").c_str());
  }
  {  // one side pointing at a patch that does not point back
    bf::PatchLayout l = layout;
    l.neighbour[0][0] = 4, l.neighbourSide[0][0] = 0;
    refuse(fitted, l, "patch 0 side 0 meets patch 4 side 0");
  }
  {  // corner ids that do not match across a side
    bf::PatchLayout l = layout;
    std::swap(l.corner[4][0], l.corner[4][2]);
    std::printf("%s\n", refuse(fitted, l, "do not share their end corners").c_str());
  }
  {  // half a border marker
    bf::PatchLayout l = layout;
    l.neighbourSide[0][1] = -1;
    refuse(fitted, l, "patch 0 side 1: neighbour 3 side -1 is not a patch side");
  }
  {  // not bicubic
    std::vector<bf::BSplineSurface> patches = fitted;
    patches[2].degreeU = 2;
    refuse(patches, layout, "patch 2 is not an open bicubic patch in R^3");
  }
  {  // corner id out of range
    bf::PatchLayout l = layout;
    l.corner[1][2] = 99;
    refuse(fitted, l, "patch 1 corner 2: layout corner 99 out of range");
  }
}

}  // namespace
