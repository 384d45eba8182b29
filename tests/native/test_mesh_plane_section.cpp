// Mesh-plane sections (shared/surfaces/mesh_plane_section.h) against analytic
// truth: the equator of a jittered sphere mesh is one closed polyline of length
// 2 pi r (within 0.5 %), a torus cut through its axis gives two closed loops,
// a plane missing the mesh gives nothing, and planes through mesh vertices
// (symbolic perturbation) still give closed polylines on the plane.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "feature_meshes.h"
#include "surfaces/mesh_plane_section.h"

namespace bf {
namespace {

using Eigen::Vector3d;

// Icosahedron subdivided `levels` times, projected on the sphere of radius R: the triangulation
// is the convex hull of its vertices, so every plane section is a convex polygon inscribed in the
// section circle.
TriangleMesh icosphere(double R, int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh m;
  for (const auto& v : {Vector3d(-1, t, 0), Vector3d(1, t, 0), Vector3d(-1, -t, 0), Vector3d(1, -t, 0),
                        Vector3d(0, -1, t), Vector3d(0, 1, t), Vector3d(0, -1, -t), Vector3d(0, 1, -t),
                        Vector3d(t, 0, -1), Vector3d(t, 0, 1), Vector3d(-t, 0, -1), Vector3d(-t, 0, 1)})
    m.vertices.push_back(R * v.normalized());
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back(R * (m.vertices[a] + m.vertices[b]).normalized());
      return mid[key] = static_cast<int>(m.vertices.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& f : m.triangles) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.triangles = std::move(next);
  }
  return m;
}

void expectOnPlane(const MeshPlaneSection& s, const Vector3d& p0, const Vector3d& n) {
  for (const auto& pl : s.polylines)
    for (const auto& p : pl.points) EXPECT_NEAR(n.normalized().dot(p - p0), 0.0, 1e-9);
}

TEST(MeshPlaneSection, SphereEquatorIsOneClosedCircle) {
  const double R = 7.0;
  const auto sphere = test::sphereSurface(R, 40);
  auto s = slice(sphere.mesh, Vector3d(0, 0, 0), Vector3d(0, 0, 1));
  ASSERT_TRUE(s) << s.message();
  ASSERT_EQ(s->polylines.size(), 1u);
  EXPECT_TRUE(s->polylines[0].closed);
  EXPECT_NEAR(polylineLength(s->polylines[0]), 2 * M_PI * R, 0.005 * 2 * M_PI * R);
  expectOnPlane(*s, Vector3d::Zero(), Vector3d(0, 0, 1));
  for (const auto& p : s->polylines[0].points) EXPECT_NEAR(p.norm(), R, 0.01 * R);
}

TEST(MeshPlaneSection, OffCentreCutsOfAnIcosphereAreTheSmallCircles) {
  const double R = 5.0;
  const TriangleMesh sphere = icosphere(R, 5);  // 10242 vertices
  const Vector3d n = Vector3d(1, 2, 2).normalized();
  for (double h : {0.0, 1.0, 3.0, 4.5}) {
    auto s = slice(sphere, h * n, 2.0 * n);  // a non-unit normal is fine
    ASSERT_TRUE(s) << s.message();
    ASSERT_EQ(s->polylines.size(), 1u) << h;
    EXPECT_TRUE(s->polylines[0].closed);
    // Convex and inscribed: shorter than the circle, by less than 0.5 %.
    const double circle = 2 * M_PI * std::sqrt(R * R - h * h), length = polylineLength(s->polylines[0]);
    EXPECT_LT(length, circle) << h;
    EXPECT_GT(length, 0.995 * circle) << h;
    expectOnPlane(*s, h * n, n);
  }
}

TEST(MeshPlaneSection, TorusThroughItsAxisGivesTwoLoops) {
  const double R = 10.0, r = 3.0;
  const auto torus = test::torusSurface(R, r, 96, 48);
  auto s = slice(torus.mesh, Vector3d(0, 0, 0), Vector3d(0, 1, 0));
  ASSERT_TRUE(s) << s.message();
  ASSERT_EQ(s->polylines.size(), 2u);
  for (const auto& pl : s->polylines) {
    EXPECT_TRUE(pl.closed);
    EXPECT_NEAR(polylineLength(pl), 2 * M_PI * r, 0.005 * 2 * M_PI * r);
  }
  // The equatorial plane of the torus cuts it in two concentric circles, radii R +- r.
  auto e = slice(torus.mesh, Vector3d(0, 0, 0), Vector3d(0, 0, 1));
  ASSERT_TRUE(e) << e.message();
  ASSERT_EQ(e->polylines.size(), 2u);
  double lengths[2] = {polylineLength(e->polylines[0]), polylineLength(e->polylines[1])};
  if (lengths[0] > lengths[1]) std::swap(lengths[0], lengths[1]);
  EXPECT_NEAR(lengths[0], 2 * M_PI * (R - r), 0.005 * 2 * M_PI * (R - r));
  EXPECT_NEAR(lengths[1], 2 * M_PI * (R + r), 0.005 * 2 * M_PI * (R + r));
}

TEST(MeshPlaneSection, PlaneMissingTheMeshGivesNothing) {
  const auto sphere = test::sphereSurface(4.0, 16);
  auto s = slice(sphere.mesh, Vector3d(0, 0, 4.5), Vector3d(0, 0, 1));
  ASSERT_TRUE(s) << s.message();
  EXPECT_TRUE(s->polylines.empty());
}

TEST(MeshPlaneSection, PlaneThroughVerticesStillGivesClosedPolylines) {
  // No jitter: the cube-sphere's middle grid row lies exactly on z = 0 (n even).
  const double R = 6.0;
  const auto sphere = test::sphereSurface(R, 40, 0.0);
  int onPlane = 0;
  for (const auto& v : sphere.mesh.vertices) onPlane += v.z() == 0.0;
  ASSERT_GT(onPlane, 100);
  auto s = slice(sphere.mesh, Vector3d(0, 0, 0), Vector3d(0, 0, 1));
  ASSERT_TRUE(s) << s.message();
  ASSERT_EQ(s->polylines.size(), 1u);
  EXPECT_TRUE(s->polylines[0].closed);
  EXPECT_NEAR(polylineLength(s->polylines[0]), 2 * M_PI * R, 0.005 * 2 * M_PI * R);
  expectOnPlane(*s, Vector3d::Zero(), Vector3d(0, 0, 1));

  // The icosphere's z = 0 plane holds 2 of the icosahedron's corners and the subdivision points between.
  const TriangleMesh ico = icosphere(R, 4);
  onPlane = 0;
  for (const auto& v : ico.vertices) onPlane += v.z() == 0.0;
  ASSERT_GE(onPlane, 2);
  auto i = slice(ico, Vector3d(0, 0, 0), Vector3d(0, 0, 1));
  ASSERT_TRUE(i) << i.message();
  ASSERT_EQ(i->polylines.size(), 1u);
  EXPECT_TRUE(i->polylines[0].closed);
  EXPECT_LT(polylineLength(i->polylines[0]), 2 * M_PI * R);
  EXPECT_GT(polylineLength(i->polylines[0]), 0.995 * 2 * M_PI * R);

  // A plane through a single vertex of the jittered sphere, in many directions.
  const auto jittered = test::sphereSurface(R, 24);
  for (int k = 0; k < 20; ++k) {
    const Vector3d p0 = jittered.mesh.vertices[37 * k + 5];
    const Vector3d n(std::cos(k), std::sin(2.0 * k), 0.3 + 0.1 * k);
    auto c = slice(jittered.mesh, p0, n);
    ASSERT_TRUE(c) << c.message();
    ASSERT_EQ(c->polylines.size(), 1u) << k;
    EXPECT_TRUE(c->polylines[0].closed) << k;
    expectOnPlane(*c, p0, n);
  }

  // A plane touching the mesh at one vertex only: nothing (the touch collapses to a point).
  const Vector3d top = *std::max_element(jittered.mesh.vertices.begin(), jittered.mesh.vertices.end(),
                                         [](const Vector3d& a, const Vector3d& b) { return a.z() < b.z(); });
  auto t = slice(jittered.mesh, top, Vector3d(0, 0, 1));
  ASSERT_TRUE(t) << t.message();
  EXPECT_TRUE(t->polylines.empty());
}

TEST(MeshPlaneSection, OpenSurfaceGivesOpenPolylines) {
  const auto cylinder = test::cylinderSurface(2.0, 6.0, 64, 24);
  auto s = slice(cylinder.mesh, Vector3d(0, 0, 0), Vector3d(1, 0, 0));
  ASSERT_TRUE(s) << s.message();
  ASSERT_EQ(s->polylines.size(), 2u);
  for (const auto& pl : s->polylines) {
    EXPECT_FALSE(pl.closed);
    EXPECT_NEAR(polylineLength(pl), 6.0, 0.005 * 6.0);
  }
}

TEST(MeshPlaneSection, BadPlaneIsAnError) {
  const auto sphere = test::sphereSurface(4.0, 8);
  EXPECT_FALSE(slice(sphere.mesh, Vector3d(0, 0, 0), Vector3d(0, 0, 0)));
  EXPECT_FALSE(slice(sphere.mesh, Vector3d(0, NAN, 0), Vector3d(0, 0, 1)));
}

}  // namespace
}  // namespace bf
