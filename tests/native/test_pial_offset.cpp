// The pial surface grown from the white (anatomy/pial_offset.h,
// native/anatomy/pial_offset_intersections.h) against analytic truth:
// concentric spheres (thickness exact), a bumpy sphere and its exact normal
// offset (the columns normal, their ends on the input pial), and a torus
// inside a sphere, whose inner equator's columns meet at the axis: the
// sulcal-midline stop, half the gap short of it; and the anatomy phantom with
// a fused sulcus (tests/support/anatomy_phantom.h), whose pial is the two
// banks' offsets trimmed at the midline cone: the columns end on their own
// bank's pial, none more than a hair past the cone.  (There the crease stops
// the columns before the midline rule does: the rule is the torus's test.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "anatomy/pial_offset.h"
#include "anatomy/pial_offset_intersections.h"
#include "../support/anatomy_phantom.h"
#include "column_meshes.h"
#include "feature_meshes.h"
#include "reconstruct/self_intersection.h"
#include "surfaces/mesh_adjacency.h"
#include "surfaces/triangle_bvh.h"

namespace bf {
namespace {

struct Grown {
  PialOffset offset;
  TriangleMesh pial;
  OffsetIntersections crossings;
};

Grown grow(const TriangleMesh& white, const TriangleMesh& inputPial, const PialOffsetOptions& options = {}) {
  const MeshAdjacency adjacency = buildMeshAdjacency(white);
  const TriangleBvh whiteTree(white), pialTree(inputPial);
  auto offset = offsetPial(white, adjacency, white.vertices, whiteTree, pialTree, options);
  EXPECT_TRUE(offset) << offset.message();
  Grown g;
  g.offset = *offset;
  auto crossings = removeOffsetIntersections(white, adjacency, g.offset, options);
  EXPECT_TRUE(crossings) << crossings.message();
  if (crossings) g.crossings = *crossings;
  g.pial.vertices = g.offset.pialVertices(white.vertices);
  g.pial.triangles = white.triangles;
  return g;
}

// Both surfaces together free of intersections, every prism positive.
void expectValid(const TriangleMesh& white, const Grown& g) {
  EXPECT_TRUE(invalidPrisms(white, g.offset).empty());
  TriangleMesh both = white;
  const int nv = static_cast<int>(white.vertices.size());
  both.vertices.insert(both.vertices.end(), g.pial.vertices.begin(), g.pial.vertices.end());
  for (const auto& t : white.triangles) both.triangles.push_back({t[0] + nv, t[1] + nv, t[2] + nv});
  auto si = meshSelfIntersects(both);
  ASSERT_TRUE(si) << si.message();
  EXPECT_EQ(*si, SelfIntersection::none);
}

TEST(PialOffset, ConcentricSpheresGiveTheirRadialDistance) {
  const TriangleMesh white = test::icosphere(20, 5);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const TriangleMesh pial = test::icosphere(22.5, 5, Eigen::Vector3d::Zero(), turn);
  const Grown g = grow(white, pial);
  double worst = 0, sag = 0;
  for (const auto& p : g.pial.vertices) worst = std::max(worst, std::abs(p.norm() - 22.5));
  // A ray meets the input pial's flat triangles at most their sag below the sphere: rc^2 / 2R for a triangle of
  // circumradius rc (to first order).
  for (const auto& t : pial.triangles) {
    const Eigen::Vector3d a = pial.vertices[t[0]], b = pial.vertices[t[1]], c = pial.vertices[t[2]];
    const double rc = (a - b).norm() * (b - c).norm() * (c - a).norm() / (2 * (b - a).cross(c - a).norm());
    sag = std::max(sag, rc * rc / (2 * 22.5));
  }
  EXPECT_LT(worst, 1.05 * sag);
  EXPECT_GT(worst, 0.5 * sag);  // the rays do meet the triangles, not the sphere's vertices only
  for (auto l : g.offset.limit) EXPECT_EQ(l, OffsetLimit::pial);
  EXPECT_EQ(g.crossings.firstTriangles, 0);
  expectValid(white, g);
}

TEST(PialOffset, BumpySphereColumnsAreNormalAndEndOnThePial) {
  const test::BumpySphere bumpy;  // R 20, bumps of 2 mm: concave radii >= 5 mm, more than the thickness
  const TriangleMesh white = bumpy.mesh(6);
  const TriangleMesh pial = bumpy.offset(white, 2.0);
  const Grown g = grow(white, pial);
  const TriangleBvh whiteTree(white), pialTree(pial);
  std::vector<double> toWhite, toPial;
  for (const auto& p : g.pial.vertices) {
    toWhite.push_back(std::abs(whiteTree.closestPoint(p).distance - 2.0));
    toPial.push_back(pialTree.closestPoint(p).distance);
  }
  std::sort(toWhite.begin(), toWhite.end());
  std::sort(toPial.begin(), toPial.end());
  // A column off the normal by a ends nearer the white by 2 (1 - cos a): 0.02 mm at 8 degrees.
  EXPECT_LT(toWhite[toWhite.size() * 95 / 100], 0.02);
  EXPECT_LT(toPial.back(), 0.01);
  expectValid(white, g);
}

TEST(PialOffset, ColumnsTowardAFocalLineStopBeforeIt) {
  // A torus (R 8, r 3) in a sphere of radius 13.  The outer equator's columns end on the sphere, 2 mm out.  The
  // inner equator's (5 mm from the axis) run toward the axis, where the closest point of the white jumps to the
  // other side and the sphere is farther: they stop at most half the gap short of it.  The axis is a focal line
  // (all meridians' columns meet there), where neighbouring columns crowd, so they may stop shorter (shrunk until
  // the surfaces do not meet), never longer.
  // Jitter 0.3 of a cell: at the default 0.4 the flipped mesh meets itself at 36 triangles.
  const test::TestSurface torus = test::torusSurface(8, 3, 120, 40, 0.3);
  const TriangleMesh& white = torus.mesh;
  const TriangleMesh pial = test::icosphere(13, 6);
  PialOffsetOptions options;
  options.gapMm = 0.4;
  const Grown g = grow(white, pial, options);
  int inner = 0, outer = 0;
  std::vector<double> angles;
  for (size_t v = 0; v < white.vertices.size(); ++v) {
    const Eigen::Vector3d& p = white.vertices[v];
    const double cosine = std::clamp(g.offset.directions[v].dot(torus.truth(static_cast<int>(v)).n), -1.0, 1.0);
    angles.push_back(std::acos(cosine) * 180 / M_PI);
    const double rho = std::hypot(p.x(), p.y());
    if (std::abs(p.z()) > 0.3) continue;
    if (rho < 5.1) {
      ++inner;
      EXPECT_LT(g.offset.thicknessMm[v], (rho - 0.2) / std::abs(g.offset.directions[v].head<2>().dot(p.head<2>() / rho)) + 0.01)
          << "inner vertex " << v;
    } else if (rho > 10.9) {
      ++outer;
      // On the sphere: |p + t d| = 13 along the column's own direction.
      EXPECT_NEAR((p + g.offset.thicknessMm[v] * g.offset.directions[v]).norm(), 13, 0.01) << "outer vertex " << v;
      EXPECT_NEAR(g.offset.thicknessMm[v], 2, 0.05) << "outer vertex " << v;
    }
  }
  EXPECT_GT(inner, 50);
  EXPECT_GT(outer, 50);
  // The columns follow the surface's normals: averaged over about 2 mm on a jittered mesh.
  std::sort(angles.begin(), angles.end());
  EXPECT_LT(angles[angles.size() * 95 / 100], 4.0);
  EXPECT_LT(angles.back(), 12.0);
  expectValid(white, g);
}

TEST(PialOffset, FusedSulcusColumnsStopAtTheMidlineOfTheBanks) {
  test::PhantomOptions o;
  o.fusedFundus = 2;  // the equator's fundus; thickness raised to 6 mm there, more than its 5.2 mm concave radius
  const test::AnatomyPhantom ph = test::makeAnatomyPhantom(o);
  ASSERT_TRUE(ph.status) << ph.status.message();
  PialOffsetOptions options;
  options.gapMm = o.fusedGap;
  const Grown g = grow(ph.white, ph.pial, options);
  const double tj = ph.fusedTheta(), band = M_PI / (2 * o.fundi);
  // The truth along each column's own direction d (smoothed normals, not the exact ones fusedHeight assumes):
  // the first of the fused pial surface along d and the midline cone theta = theta_j along d less half the gap.
  auto polar = [&](const Eigen::Vector3d& x) {
    const Eigen::Vector3d r = x - o.centre;
    return std::atan2(std::hypot(r.x(), r.y()), r.z());
  };
  const TriangleBvh pialTree(ph.pial);
  std::vector<double> onBanks, elsewhere;
  int midline = 0, crossed = 0;
  double acrossMm = 0;  // how far past the cone the worst column ends
  for (size_t v = 0; v < ph.white.vertices.size(); ++v) {
    const Eigen::Vector3d& p = ph.white.vertices[v];
    const Eigen::Vector3d& d = g.offset.directions[v];
    const double th = ph.vertexTheta[v], side = th - tj;
    double truth = options.maxThicknessMm;
    const SegmentHit hit = pialTree.firstHit(p, p + truth * d);
    if (hit.triangle >= 0) truth = hit.t * truth;
    const double t = g.offset.thicknessMm[v];
    if (std::abs(side) < band) {
      if (std::abs(side) > 1e-6 && (polar(p + truth * d) - tj) * side < 0) {  // the ray meets the cone first
        double lo = 0, hi = truth;
        for (int i = 0; i < 60; ++i) ((polar(p + 0.5 * (lo + hi) * d) - tj) * side > 0 ? lo : hi) = 0.5 * (lo + hi);
        truth = std::min(truth, lo - 0.5 * options.gapMm);
      }
      const Eigen::Vector3d tip = p + t * d;
      if (std::abs(side) > 1e-6 && (polar(tip) - tj) * side <= 0) {
        ++crossed;
        acrossMm = std::max(acrossMm, (tip - o.centre).norm() * std::abs(std::sin(polar(tip) - tj)));
      }
      onBanks.push_back(std::abs(t - truth));
      midline += g.offset.limit[v] == OffsetLimit::midline;
    } else {
      elsewhere.push_back(std::abs(t - truth));
    }
  }
  std::sort(onBanks.begin(), onBanks.end());
  std::sort(elsewhere.begin(), elsewhere.end());
  std::printf("fused banks: %zu vertices, %d stopped by the midline, %d across it (at most %.4f mm), |t - truth| p95 "
              "%.4f max %.4f mm; elsewhere p95 %.4f max %.4f mm\n",
              onBanks.size(), midline, crossed, acrossMm, onBanks[onBanks.size() * 95 / 100], onBanks.back(),
              elsewhere[elsewhere.size() * 95 / 100], elsewhere.back());
  // Beside the fundus the columns of the two banks run almost along the cone (their directions are smoothed
  // normals, and the normals there meet it at grazing angles), so where a column reaches it is ill-conditioned:
  // a few end past it, but by less than half the gap, so the two banks' pial sheets still do not meet.
  EXPECT_LT(crossed, 0.005 * onBanks.size());
  EXPECT_LT(acrossMm, 0.5 * options.gapMm);
  EXPECT_LT(onBanks[onBanks.size() * 95 / 100], 0.15);
  EXPECT_LT(elsewhere[elsewhere.size() * 95 / 100], 0.05);
  expectValid(ph.white, g);
}

TEST(PialOffset, RejectsMismatchedInputs) {
  const TriangleMesh white = test::icosphere(20, 2), pial = test::icosphere(22, 2);
  const MeshAdjacency adjacency = buildMeshAdjacency(white);
  const TriangleBvh whiteTree(white), pialTree(pial);
  std::vector<Eigen::Vector3d> fewer(white.vertices.begin(), white.vertices.end() - 1);
  auto r = offsetPial(white, adjacency, fewer, whiteTree, pialTree);
  ASSERT_FALSE(r);
  EXPECT_NE(r.message().find("smoothed positions"), std::string::npos) << r.message();
  PialOffsetOptions bad;
  bad.shrink = 1.5;
  EXPECT_FALSE(offsetPial(white, adjacency, white.vertices, whiteTree, pialTree, bad));
}

}  // namespace
}  // namespace bf
