// Surface nesting on analytic shapes: two concentric spheres (every signed
// distance is the radius difference, up to the outer mesh's sag) and a
// sphere poking out of another (the vertices outside are those beyond the
// outer sphere, the surfaces cross).
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "anatomy/surface_nesting.h"
#include "column_meshes.h"

namespace bf {
namespace {

using test::icosphere;

const Eigen::Matrix3d kTurn =
    (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX())).toRotationMatrix();

// How far the faces of a mesh inscribed in the sphere of radius R about the
// origin dip inside it: R minus the smallest distance of a face plane from
// the centre.  The polyhedron lies between the spheres R - sag and R.
double sagOf(const TriangleMesh& m, double R) {
  double nearest = R;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    nearest = std::min(nearest, std::abs(n.dot(a)));
  }
  return R - nearest;
}

TEST(SurfaceNesting, ConcentricSpheresAreApartByTheRadiusDifference) {
  const double r = 7.0, R = 10.0;
  const TriangleMesh inner = icosphere(r, 4);
  const TriangleMesh outer = icosphere(R, 5, Eigen::Vector3d::Zero(), kTurn);
  const double sag = sagOf(outer, R);
  ASSERT_LT(sag, 0.05);
  auto n = measureNesting(inner, outer);
  ASSERT_TRUE(n.isOk()) << n.message();
  EXPECT_EQ(n->vertices, static_cast<int>(inner.vertices.size()));
  EXPECT_EQ(n->outside, 0);
  EXPECT_EQ(n->on, 0);
  EXPECT_FALSE(n->surfacesIntersect);
  EXPECT_EQ(n->crossingTriangles, 0);
  for (double d : {n->minMm, n->p1Mm, n->medianMm}) {
    EXPECT_GE(d, R - r - sag - 1e-9);
    EXPECT_LE(d, R - r + 1e-9);
  }
  // The other way round everything is outside, by the same amount.
  auto out = measureNesting(outer, inner);
  ASSERT_TRUE(out.isOk());
  EXPECT_EQ(out->outside, out->vertices);
  EXPECT_NEAR(out->medianMm, -(R - r), sagOf(inner, r) + 1e-9);
  EXPECT_FALSE(out->surfacesIntersect);

  auto json = nestingJson(*n);
  EXPECT_EQ(json.find("vertices")->asNumber(), n->vertices);
  EXPECT_FALSE(json.find("surfaces_intersect")->asBool());
}

TEST(SurfaceNesting, PokingSphereIsOutsideWhereItLeavesTheOuterOne) {
  // Radius 5 centred 7 mm off the centre of a radius-10 sphere: its cap
  // beyond x = 124/14 mm leaves the outer sphere, by up to 2 mm.
  const double r = 5.0, R = 10.0;
  const TriangleMesh inner = icosphere(r, 4, Eigen::Vector3d(7, 0, 0));
  const TriangleMesh outer = icosphere(R, 5, Eigen::Vector3d::Zero(), kTurn);
  const double sag = sagOf(outer, R);
  int beyond = 0, beyondInscribed = 0;  // vertices surely outside, and possibly outside
  double farthest = 0;
  for (const auto& v : inner.vertices) {
    farthest = std::max(farthest, v.norm());
    beyond += v.norm() > R;
    beyondInscribed += v.norm() > R - sag;
  }
  ASSERT_GT(beyond, 100);
  auto n = measureNesting(inner, outer);
  ASSERT_TRUE(n.isOk()) << n.message();
  EXPECT_GE(n->outside + n->on, beyond);
  EXPECT_LE(n->outside, beyondInscribed);
  EXPECT_TRUE(n->surfacesIntersect);
  EXPECT_GT(n->crossingTriangles, 0);
  // The farthest vertex is outside by its distance to the outer sphere, up to the sag.
  EXPECT_GE(n->minMm, -(farthest - R + sag) - 1e-9);
  EXPECT_LE(n->minMm, -(farthest - R) + 1e-9);
  EXPECT_NEAR(farthest, 12.0, 0.01);
  EXPECT_LT(n->p1Mm, 0.0);
  EXPECT_GT(n->medianMm, 0.0);  // most of it is inside

  // Masked to the part well inside the outer sphere: nothing outside, no crossing.
  std::vector<uint8_t> mask(inner.vertices.size(), 0);
  int kept = 0;
  for (size_t v = 0; v < mask.size(); ++v)
    if (inner.vertices[v].norm() < R - 1.0) mask[v] = 1, ++kept;
  auto masked = measureNesting(inner, outer, mask);
  ASSERT_TRUE(masked.isOk());
  EXPECT_EQ(masked->vertices, kept);
  EXPECT_EQ(masked->outside, 0);
  EXPECT_FALSE(masked->surfacesIntersect);
  EXPECT_GT(masked->minMm, 1.0 - sag);
}

TEST(SurfaceNesting, IdenticalSurfacesTouchEverywhere) {
  const TriangleMesh s = icosphere(6.0, 3);
  auto n = measureNesting(s, s);
  ASSERT_TRUE(n.isOk());
  EXPECT_EQ(n->on, n->vertices);
  EXPECT_EQ(n->outside, 0);
  EXPECT_TRUE(n->surfacesIntersect);  // touching is meeting
}

TEST(SurfaceNesting, RejectsBadInput) {
  const TriangleMesh s = icosphere(6.0, 2);
  EXPECT_FALSE(measureNesting(s, s, std::vector<uint8_t>(3, 1)).isOk());
  TriangleMesh open = s;
  open.triangles.pop_back();
  auto r = measureNesting(s, open);
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("not closed"), std::string::npos) << r.message();
  TriangleMesh broken = s;
  broken.triangles[0][1] = static_cast<int>(s.vertices.size());
  EXPECT_FALSE(measureNesting(broken, s).isOk());
}

}  // namespace
}  // namespace bf
