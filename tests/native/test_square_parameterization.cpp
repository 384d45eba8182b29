// Macro element -> unit square (macro/square_parameterization.h) against
// analytic truth: mean value coordinates reproduce linear functions, so a
// planar rectangle maps by its affine map and a developable quarter cylinder
// by its unrolling followed by the affine map; a bumpy disk must map one-to-one
// with its border on the sides at the 3D arc length (or the given spacing);
// each bad input gives its own error.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Geometry>

#include "column_meshes.h"
#include "disk_meshes.h"
#include "macro/square_parameterization.h"

namespace bf {
namespace {

using test::GridDisk;

double signedArea(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

// The 3D triangles of a planar or developable test mesh must be proper (the input is what the test claims).
void expectProperTriangles(const TriangleMesh& m) {
  for (const auto& f : m.triangles)
    ASSERT_GT((m.vertices[f[1]] - m.vertices[f[0]]).cross(m.vertices[f[2]] - m.vertices[f[0]]).norm(), 1e-6);
}

// What one-to-one onto the square with the corners in place means, checked from scratch: every (u,v) triangle
// counter-clockwise, the areas summing to the square's, every vertex in [0,1]^2, corner i exactly at square corner
// i, and the border loop `loop` (starting anywhere) going round the sides in order: the vertices between corner i
// and corner i+1 on side i's line with the side parameter strictly increasing.  Returns the side parameters.
std::array<std::vector<double>, 4> checkOneToOne(const TriangleMesh& m, const SquareParameterization& p,
                                                 const std::vector<int>& loop, const std::array<int, 4>& corners) {
  std::array<std::vector<double>, 4> sideT;
  EXPECT_EQ(p.uv.size(), m.vertices.size());
  double total = 0, smallest = 1;
  for (const auto& f : m.triangles) {
    const double a = signedArea(p.uv[f[0]], p.uv[f[1]], p.uv[f[2]]);
    smallest = std::min(smallest, a);
    total += a;
  }
  EXPECT_GT(smallest, 0);
  EXPECT_NEAR(total, 1.0, 1e-12);
  for (const auto& q : p.uv) {
    EXPECT_GE(q.x(), 0);
    EXPECT_LE(q.x(), 1);
    EXPECT_GE(q.y(), 0);
    EXPECT_LE(q.y(), 1);
  }
  const Eigen::Vector2d square[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(p.uv[corners[i]].x(), square[i].x()) << "corner " << i;
    EXPECT_EQ(p.uv[corners[i]].y(), square[i].y()) << "corner " << i;
  }
  const int nb = static_cast<int>(loop.size());
  const int start = static_cast<int>(std::find(loop.begin(), loop.end(), corners[0]) - loop.begin());
  int side = 0;
  for (int k = 0; k <= nb; ++k) {
    const int v = loop[(start + k) % nb];
    const Eigen::Vector2d q = p.uv[v];
    // Side line and parameter: (t, 0), (1, t), (1 - t, 1), (0, 1 - t).
    const double line[4] = {q.y(), q.x() - 1, q.y() - 1, q.x()};
    const double t[4] = {q.x(), q.y(), 1 - q.x(), 1 - q.y()};
    EXPECT_EQ(line[side], 0) << "border vertex " << v << " off side " << side;
    if (!sideT[side].empty()) EXPECT_GT(t[side], sideT[side].back()) << "side " << side << " not in order at " << v;
    sideT[side].push_back(t[side]);
    if (side < 3 && v == corners[side + 1]) {
      ++side;
      sideT[side].push_back(0);
    }
  }
  EXPECT_EQ(side, 3);
  return sideT;
}

// (1) Planar rectangle, jittered interior and border: the map is (x / W, y / H).
TEST(SquareParameterization, PlanarRectangleMapsByItsAffineMap) {
  const double W = 3.0, H = 2.0;
  const GridDisk g = test::planarRectangle(30, 20, W, H, 0.2, 7);
  expectProperTriangles(g.mesh);
  auto p = parameterizeOnSquare(g.mesh, g.gridCorners());
  ASSERT_TRUE(p.isOk()) << p.message();
  double worst = 0;
  for (size_t v = 0; v < g.mesh.vertices.size(); ++v) {
    const Eigen::Vector2d truth(g.mesh.vertices[v].x() / W, g.mesh.vertices[v].y() / H);
    worst = std::max(worst, (p->uv[v] - truth).cwiseAbs().maxCoeff());
  }
  std::printf("planar rectangle %dx%d: max |uv - (x/W, y/H)| = %.3g, min lambda = %.3g\n", g.nx, g.ny, worst,
              p->minMeanValueCoordinate);
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(p->minMeanValueCoordinate, 0);
  checkOneToOne(g.mesh, *p, g.borderLoop(), g.gridCorners());
}

// The same rectangle with every triangle turned over: its border loop runs the other way, so the corners are
// given as (0,0), (0,H), (W,H), (W,0), and the map is the transposed affine map (y / H, x / W), counter-clockwise
// in the turned triangles' order.
TEST(SquareParameterization, TurnedMeshTakesItsCornersTheOtherWayRound) {
  const double W = 3.0, H = 2.0;
  GridDisk g = test::planarRectangle(30, 20, W, H, 0.2, 8);
  for (auto& f : g.mesh.triangles) std::swap(f[1], f[2]);
  const auto c = g.gridCorners();
  const std::array<int, 4> corners = {c[0], c[3], c[2], c[1]};
  auto p = parameterizeOnSquare(g.mesh, corners);
  ASSERT_TRUE(p.isOk()) << p.message();
  double worst = 0;
  for (size_t v = 0; v < g.mesh.vertices.size(); ++v) {
    const Eigen::Vector2d truth(g.mesh.vertices[v].y() / H, g.mesh.vertices[v].x() / W);
    worst = std::max(worst, (p->uv[v] - truth).cwiseAbs().maxCoeff());
  }
  std::printf("turned rectangle: max |uv - (y/H, x/W)| = %.3g\n", worst);
  EXPECT_LT(worst, 1e-9);
  std::vector<int> loop = g.borderLoop();
  std::reverse(loop.begin(), loop.end());
  checkOneToOne(g.mesh, *p, loop, corners);
  // The grid's own corner order now runs against the loop.
  EXPECT_FALSE(parameterizeOnSquare(g.mesh, c).isOk());
}

// (2) Quarter cylinder, irregular columns, jittered heights: the unrolled affine map (s / S, z / L).
TEST(SquareParameterization, DevelopableQuarterCylinderMapsByItsUnrolling) {
  const test::QuarterCylinder q = test::quarterCylinder(24, 16, 5.0, 7.0, 0.25, 11);
  expectProperTriangles(q.grid.mesh);
  auto p = parameterizeOnSquare(q.grid.mesh, q.grid.gridCorners());
  ASSERT_TRUE(p.isOk()) << p.message();
  const double S = q.s.back();
  double worst = 0;
  for (int j = 0; j <= q.grid.ny; ++j)
    for (int i = 0; i <= q.grid.nx; ++i) {
      const int v = q.grid.id(i, j);
      const Eigen::Vector2d truth(q.s[i] / S, q.z[v] / q.L);
      worst = std::max(worst, (p->uv[v] - truth).cwiseAbs().maxCoeff());
    }
  std::printf("quarter cylinder %dx%d: max |uv - (s/S, z/L)| = %.3g\n", q.grid.nx, q.grid.ny, worst);
  EXPECT_LT(worst, 1e-9);
  checkOneToOne(q.grid.mesh, *p, q.grid.borderLoop(), q.grid.gridCorners());
}

// Irregular corners on the bumpy disk's border: loop positions 3, 3 + 0.6 n, 3 + 1.7 n, 3 + 2.9 n of 4 n.
std::array<int, 4> bumpyCorners(const GridDisk& g) {
  const std::vector<int> loop = g.borderLoop();
  const int n = g.nx;
  return {loop[3], loop[3 + 6 * n / 10], loop[3 + 17 * n / 10], loop[3 + 29 * n / 10]};
}

// (3) Bumpy disk with irregular triangles: one-to-one, corners at the corners, border on the sides in order at
// the 3D arc length of each side.
TEST(SquareParameterization, BumpyDiskIsOneToOneWithItsBorderAtArcLength) {
  const GridDisk g = test::bumpyDisk(40, 0.3, 5);
  const std::array<int, 4> corners = bumpyCorners(g);
  auto p = parameterizeOnSquare(g.mesh, corners);
  ASSERT_TRUE(p.isOk()) << p.message();
  const auto sideT = checkOneToOne(g.mesh, *p, g.borderLoop(), corners);
  // Arc length along each side, from the 3D positions.
  const std::vector<int> loop = g.borderLoop();
  const int nb = static_cast<int>(loop.size());
  int k = static_cast<int>(std::find(loop.begin(), loop.end(), corners[0]) - loop.begin());
  double worst = 0;
  for (int s = 0; s < 4; ++s) {
    std::vector<double> arc = {0};
    for (size_t e = 1; e < sideT[s].size(); ++e, ++k)
      arc.push_back(arc.back() + (g.mesh.vertices[loop[(k + 1) % nb]] - g.mesh.vertices[loop[k % nb]]).norm());
    for (size_t e = 0; e < arc.size(); ++e) worst = std::max(worst, std::abs(sideT[s][e] - arc[e] / arc.back()));
  }
  std::printf("bumpy disk %d vertices: border vs arc length %.3g, min lambda %.3g, min area ratio %.3g, clamped %d\n",
              static_cast<int>(g.mesh.vertices.size()), worst, p->minMeanValueCoordinate, p->minAreaRatio,
              p->clampedVertices);
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(p->minAreaRatio, 0);
  // The border list starts at corner 0 and holds the corners at cornerIndex.
  ASSERT_EQ(p->border.size(), loop.size());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(p->border[p->cornerIndex[i]], corners[i]);
}

// (4) Given side parameters are used exactly.
TEST(SquareParameterization, GivenSideParametersAreHonouredExactly) {
  const GridDisk g = test::bumpyDisk(30, 0.3, 9);
  const std::array<int, 4> corners = bumpyCorners(g);
  auto first = parameterizeOnSquare(g.mesh, corners);
  ASSERT_TRUE(first.isOk()) << first.message();
  SquareSideParameters given;
  for (int s = 0; s < 4; ++s) {
    const int count = (s == 3 ? static_cast<int>(first->border.size()) : first->cornerIndex[s + 1]) -
                      first->cornerIndex[s] + 1;
    for (int k = 0; k < count; ++k) {
      const double x = static_cast<double>(k) / (count - 1);
      given.parameters[s].push_back(s % 2 == 0 ? x * x : x);  // quadratic spacing on sides 0 and 2, uniform on 1, 3
    }
  }
  auto p = parameterizeOnSquare(g.mesh, corners, given);
  ASSERT_TRUE(p.isOk()) << p.message();
  checkOneToOne(g.mesh, *p, g.borderLoop(), corners);
  // Side s's vertices from the grid's own border loop, each exactly at the side's point of its given value:
  // (t, 0), (1, t), (1 - t, 1), (0, 1 - t).
  const std::vector<int> loop = g.borderLoop();
  const int nb = static_cast<int>(loop.size());
  int k = static_cast<int>(std::find(loop.begin(), loop.end(), corners[0]) - loop.begin());
  for (int s = 0; s < 4; ++s) {
    const std::vector<double>& t = given.parameters[s];
    for (size_t e = 0; e < t.size(); ++e) {
      const Eigen::Vector2d q = p->uv[loop[(k + e) % nb]];
      const Eigen::Vector2d expected = s == 0 ? Eigen::Vector2d(t[e], 0) : s == 1 ? Eigen::Vector2d(1, t[e])
                                     : s == 2 ? Eigen::Vector2d(1 - t[e], 1) : Eigen::Vector2d(0, 1 - t[e]);
      EXPECT_EQ(q.x(), expected.x()) << "side " << s << " vertex " << e;
      EXPECT_EQ(q.y(), expected.y()) << "side " << s << " vertex " << e;
    }
    k += static_cast<int>(t.size()) - 1;
    EXPECT_EQ(loop[k % nb], corners[(s + 1) % 4]);
  }
  // And the interior moved with the border: the spacing is not the arc length's.
  double moved = 0;
  for (size_t v = 0; v < p->uv.size(); ++v) moved = std::max(moved, (p->uv[v] - first->uv[v]).norm());
  EXPECT_GT(moved, 1e-2);
}

// Two neighbouring elements agree along their shared side: the left one is given a quadratic spacing on it (its
// side 1, upwards), the right one the same values reversed and as 1 - t (its side 3 runs downwards), and the
// shared vertices get the same v on both, to the rounding of 1 - (1 - t) (at most half an ulp of 1).
TEST(SquareParameterization, NeighboursAgreeAlongASharedSide) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  const int n = 12;
  std::vector<double> sharedY(n + 1);
  for (int j = 0; j <= n; ++j) sharedY[j] = j == 0 || j == n ? j : j + u(rng);  // the shared column, unevenly
  auto height = [](double x, double y) { return 0.2 * std::sin(x) * std::cos(0.7 * y); };
  auto half = [&](double x0) {
    return test::gridDisk(n, n, [&, x0](int i, int j) {
      const double x = x0 + i, y = (x0 == 0 ? i == n : i == 0) ? sharedY[j] : j;
      return Eigen::Vector3d(x, y, height(x, y));
    });
  };
  const GridDisk left = half(0), right = half(n);
  SquareSideParameters leftSides;
  for (int j = 0; j <= n; ++j) leftSides.parameters[1].push_back(static_cast<double>(j * j) / (n * n));
  auto pl = parameterizeOnSquare(left.mesh, left.gridCorners(), leftSides);
  ASSERT_TRUE(pl.isOk()) << pl.message();
  SquareSideParameters rightSides;
  for (int j = n; j >= 0; --j) rightSides.parameters[3].push_back(1 - leftSides.parameters[1][j]);
  auto pr = parameterizeOnSquare(right.mesh, right.gridCorners(), rightSides);
  ASSERT_TRUE(pr.isOk()) << pr.message();
  double worst = 0;
  for (int j = 0; j <= n; ++j) {
    worst = std::max(worst, std::abs(pr->uv[right.id(0, j)].y() - pl->uv[left.id(n, j)].y()));
    EXPECT_EQ(pr->uv[right.id(0, j)].x(), 0);
    EXPECT_EQ(pl->uv[left.id(n, j)].x(), 1);
  }
  std::printf("neighbours: shared side's v differs by %.3g\n", worst);
  EXPECT_LE(worst, 0x1p-53);
  // The right element's own arc length on that side is another spacing: without the given parameters the
  // shared vertices would not agree.
  auto own = parameterizeOnSquare(right.mesh, right.gridCorners());
  ASSERT_TRUE(own.isOk());
  double gap = 0;
  for (int j = 0; j <= n; ++j) gap = std::max(gap, std::abs(own->uv[right.id(0, j)].y() - pl->uv[left.id(n, j)].y()));
  EXPECT_GT(gap, 1e-2);
}

// (5) Rejected inputs, each with its own message.
void expectError(const Result<SquareParameterization>& r, const std::string& part) {
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find(part), std::string::npos) << r.message();
}

TEST(SquareParameterization, RejectsMeshesThatAreNotDisks) {
  const GridDisk g = test::planarRectangle(6, 5, 6, 5, 0.1, 1);
  const auto corners = g.gridCorners();
  // A closed sphere: no border loop.
  expectError(parameterizeOnSquare(test::octaSphere(2), {0, 1, 2, 3}),
              "not a topological disk: 1 component, 0 border loops, Euler characteristic 2");
  // An annulus: the grid without its middle cells.
  {
    TriangleMesh annulus = g.mesh;
    annulus.triangles.clear();
    for (size_t t = 0; t < g.mesh.triangles.size(); ++t) {
      const int cell = static_cast<int>(t / 2), i = cell % g.nx, j = cell / g.nx;
      if (!(i >= 2 && i <= 3 && j >= 2 && j <= 2)) annulus.triangles.push_back(g.mesh.triangles[t]);
    }
    expectError(parameterizeOnSquare(annulus, corners),
                "not a topological disk: 1 component, 2 border loops, Euler characteristic 0");
  }
  // Two disks.
  {
    TriangleMesh two = g.mesh;
    const int nv = static_cast<int>(two.vertices.size());
    for (const auto& v : g.mesh.vertices) two.vertices.push_back(v + Eigen::Vector3d(10, 0, 0));
    for (const auto& f : g.mesh.triangles) two.triangles.push_back({f[0] + nv, f[1] + nv, f[2] + nv});
    expectError(parameterizeOnSquare(two, corners),
                "not a topological disk: 2 components, 2 border loops, Euler characteristic 2");
  }
  // A non-manifold edge: a third triangle on an interior edge.
  {
    TriangleMesh fin = g.mesh;
    fin.vertices.push_back({2, 2, 1});
    const auto& f = fin.triangles[20];
    fin.triangles.push_back({f[0], f[1], static_cast<int>(fin.vertices.size()) - 1});
    expectError(parameterizeOnSquare(fin, corners), "is in 3 triangles");
  }
  // One triangle turned over.
  {
    TriangleMesh turned = g.mesh;
    std::swap(turned.triangles[20][1], turned.triangles[20][2]);
    expectError(parameterizeOnSquare(turned, corners), "not consistently oriented");
  }
  // Two disks sharing one corner vertex (a pinch on the border).
  {
    TriangleMesh bow = g.mesh;
    const int nv = static_cast<int>(bow.vertices.size());
    const int shared = g.id(g.nx, g.ny);
    // The second copy without its vertex (0, 0) (index 0), which becomes the first copy's corner (6, 5).
    for (size_t v = 1; v < g.mesh.vertices.size(); ++v) bow.vertices.push_back(g.mesh.vertices[v] + Eigen::Vector3d(6, 5, 0));
    for (const auto& f : g.mesh.triangles) {
      std::array<int, 3> h{};
      for (int c = 0; c < 3; ++c) h[c] = f[c] == g.id(0, 0) ? shared : f[c] + nv - 1;
      bow.triangles.push_back(h);
    }
    expectError(parameterizeOnSquare(bow, corners), "starts two border edges");
  }
  // A sphere hanging from the disk by two interior vertices: one component, one border loop and Euler
  // characteristic 1 + 2 - 2 = 1 like a disk, but those vertices' triangles form two fans.
  {
    TriangleMesh hung = g.mesh;
    const TriangleMesh ball = test::octaSphere(1);
    const int nv = static_cast<int>(hung.vertices.size()), a = g.id(2, 2), b = g.id(4, 3);
    for (size_t v = 2; v < ball.vertices.size(); ++v) hung.vertices.push_back(ball.vertices[v] + Eigen::Vector3d(3, 2, 2));
    for (const auto& f : ball.triangles) {
      std::array<int, 3> h{};
      for (int c = 0; c < 3; ++c) h[c] = f[c] == 0 ? a : f[c] == 1 ? b : f[c] + nv - 2;
      hung.triangles.push_back(h);
    }
    expectError(parameterizeOnSquare(hung, corners),
                "the triangles around vertex " + std::to_string(a) + " form more than one fan");
  }
  // An unused vertex.
  {
    TriangleMesh extra = g.mesh;
    extra.vertices.push_back({9, 9, 9});
    expectError(parameterizeOnSquare(extra, corners), "is in no triangle");
  }
}

TEST(SquareParameterization, RejectsBadCornersAndSideParameters) {
  const GridDisk g = test::planarRectangle(6, 5, 6, 5, 0.1, 2);
  const auto c = g.gridCorners();
  expectError(parameterizeOnSquare(g.mesh, {c[0], c[1], c[2], 1000}), "corner 3 is vertex 1000, not in [0, 42)");
  expectError(parameterizeOnSquare(g.mesh, {c[0], g.id(3, 3), c[2], c[3]}), "corner 1 (vertex 24) is not on the border");
  expectError(parameterizeOnSquare(g.mesh, {c[0], c[1], c[1], c[3]}), "corners 1 and 2 are both vertex 6");
  expectError(parameterizeOnSquare(g.mesh, {c[0], c[2], c[1], c[3]}), "not in the order of the border loop");
  expectError(parameterizeOnSquare(g.mesh, {c[0], c[3], c[2], c[1]}), "the corners run against the border loop");
  // Side parameters: wrong count, not from 0 to 1, not increasing.
  SquareSideParameters wrong;
  wrong.parameters[1] = {0, 0.5, 1};
  expectError(parameterizeOnSquare(g.mesh, c, wrong), "side 1 (corner 1 to corner 2) has 6 vertices but 3 parameters");
  wrong.parameters[1] = {0, 0.2, 0.4, 0.6, 0.8, 0.9};
  expectError(parameterizeOnSquare(g.mesh, c, wrong), "must run from exactly 0 to exactly 1");
  wrong.parameters[1] = {0, 0.2, 0.6, 0.4, 0.8, 1};
  expectError(parameterizeOnSquare(g.mesh, c, wrong), "do not increase strictly at vertex 3 of the side");
}

TEST(SquareParameterization, RejectsBreaksOfFloatersConditions) {
  // An interior edge between two vertices of one side: corners chosen so that the grid's corner cell (0,0),
  // split along (1,0)-(0,1) here, has both of those on side 3.
  const GridDisk g = test::gridDisk(4, 4, [](int i, int j) { return Eigen::Vector3d(i, j, 0); },
                                    [](int i, int j) { return i == 0 && j == 0; });
  const std::vector<int> loop = g.borderLoop();
  // Corners at loop positions 2, 6, 10, 14: side 3 runs from position 14 through 15, 0 (vertex (0,0)) to 2.
  expectError(parameterizeOnSquare(g.mesh, {loop[2], loop[6], loop[10], loop[14]}),
              "interior edge 1-5 joins two vertices of side 3");
  // With the grid's own corners that edge joins side 0 to side 3, which Floater's theorem allows.
  auto allowed = parameterizeOnSquare(g.mesh, g.gridCorners());
  ASSERT_TRUE(allowed.isOk()) << allowed.message();
  checkOneToOne(g.mesh, *allowed, loop, g.gridCorners());
  // A zero-area triangle at an interior vertex: (2,2) moved onto the segment from (1,1) to (2,1), so the
  // triangle of those three (cell (1,1)) has no area and its angle at (2,2) is pi.
  GridDisk flat = test::gridDisk(4, 4, [](int i, int j) { return Eigen::Vector3d(i, j, 0); });
  flat.mesh.vertices[flat.id(2, 2)] = Eigen::Vector3d(1.5, 1, 0);
  expectError(parameterizeOnSquare(flat.mesh, flat.gridCorners()), "is degenerate (zero area)");
}

// Not a test of speed: prints the time for a 50 K-vertex bumpy disk (asserts only that it is one-to-one).
TEST(SquareParameterization, TimesA50KVertexDisk) {
  const GridDisk g = test::bumpyDisk(223, 0.3, 17);
  const std::array<int, 4> corners = bumpyCorners(g);
  const auto start = std::chrono::steady_clock::now();
  auto p = parameterizeOnSquare(g.mesh, corners);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(p.isOk()) << p.message();
  std::printf("square parameterization of %zu vertices, %zu triangles: %.3f s (min lambda %.3g, min area ratio %.3g)\n",
              g.mesh.vertices.size(), g.mesh.triangles.size(), seconds, p->minMeanValueCoordinate, p->minAreaRatio);
  checkOneToOne(g.mesh, *p, g.borderLoop(), corners);
}

}  // namespace
}  // namespace bf
