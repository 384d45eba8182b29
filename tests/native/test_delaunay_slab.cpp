// The Delaunay slab (native/reconstruct/delaunay_slab.h) on analytic
// sections: its solid against the frustum the two contours sample, and its
// purity (the ids it is given only name points, they decide nothing).
#include "reconstruct/delaunay_slab.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace bf {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A counter-clockwise regular polygon inscribed in the circle.
Contour circle(double cu, double cv, double radius, int n) {
  Contour c;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    c.emplace_back(cu + radius * std::cos(a), cv + radius * std::sin(a));
  }
  return c;
}

SectionMesh section(double offset, std::vector<Contour> contours, int index) {
  Section s;
  s.offset = offset;
  s.contours = std::move(contours);
  SectionMesh mesh;
  const Status status = buildSection(s, index, mesh);
  EXPECT_TRUE(status.isOk()) << status.message();
  return mesh;
}

struct Ids {
  int baseA, baseB, firstNew;
};

Eigen::Vector3d position(const SectionMesh& A, const SectionMesh& B, const DelaunaySlab& slab, const Ids& ids,
                         int g) {
  if (g >= ids.firstNew) return slab.points[g - ids.firstNew];
  const SectionMesh& S = g >= ids.baseB ? B : A;
  const Eigen::Vector2d& p = S.points[g - (g >= ids.baseB ? ids.baseB : ids.baseA)];
  return {p.x(), p.y(), S.offset};
}

double volume(const SectionMesh& A, const SectionMesh& B, const DelaunaySlab& slab, const Ids& ids) {
  double v = 0;
  for (const auto& t : slab.tets) {
    const Eigen::Vector3d p0 = position(A, B, slab, ids, t[0]);
    v += (position(A, B, slab, ids, t[1]) - p0)
             .dot((position(A, B, slab, ids, t[2]) - p0).cross(position(A, B, slab, ids, t[3]) - p0)) /
         6.0;
  }
  return v;
}

double frustum(double h, double r1, double r2) { return kPi * h * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0; }

// Two concentric convex sections: every tetrahedron of the convex hull is
// kept, so the solid lies between the frustums of the polygons' inscribed
// and circumscribed circles.
TEST(ReconstructDelaunaySlab, FrustumBetweenTwoCircles) {
  const int n1 = 64, n2 = 48;
  const double r1 = 10, r2 = 7, h = 1.0;
  const SectionMesh A = section(0.0, {circle(0, 0, r1, n1)}, 0), B = section(h, {circle(0.3, 0, r2, n2)}, 1);
  const Ids ids{0, n1, n1 + n2};
  const DelaunaySlab slab = delaunaySlab(A, B, ids.baseA, ids.baseB, ids.firstNew, 8);
  EXPECT_TRUE(slab.checked);
  EXPECT_TRUE(slab.stands);
  EXPECT_EQ(slab.conflicts, 0);
  const double v = volume(A, B, slab, ids);
  EXPECT_GT(v, frustum(h, r1 * std::cos(kPi / n1), r2 * std::cos(kPi / n2)));
  EXPECT_LT(v, frustum(h, r1, r2));
}

// A contour appearing in one section (its skeleton goes to mid-height): the
// same slab whatever ids the sections and the new points are given.
TEST(ReconstructDelaunaySlab, IdsDecideNothing) {
  const SectionMesh A = section(0.0, {circle(0, 0, 10, 40)}, 0);
  const SectionMesh B = section(0.8, {circle(0, 0, 9, 36), circle(16, 0, 2, 12)}, 1);
  const int nA = static_cast<int>(A.points.size()), nB = static_cast<int>(B.points.size());
  const Ids first{0, nA, nA + nB}, second{1000, 1000 + nA, 5000};
  const DelaunaySlab a = delaunaySlab(A, B, first.baseA, first.baseB, first.firstNew, 8);
  const DelaunaySlab b = delaunaySlab(A, B, second.baseA, second.baseB, second.firstNew, 8);
  ASSERT_TRUE(a.checked);
  EXPECT_GT(a.skeleton, 0);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) EXPECT_EQ(a.points[i], b.points[i]);
  auto rename = [&](int g) {
    return g >= first.firstNew ? g - first.firstNew + second.firstNew
           : g >= first.baseB  ? g - first.baseB + second.baseB
                               : g - first.baseA + second.baseA;
  };
  ASSERT_EQ(a.faces.size(), b.faces.size());
  for (size_t f = 0; f < a.faces.size(); ++f)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(rename(a.faces[f][c]), b.faces[f][c]);
  ASSERT_EQ(a.tets.size(), b.tets.size());
  for (size_t t = 0; t < a.tets.size(); ++t)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(rename(a.tets[t][c]), b.tets[t][c]);
  EXPECT_NEAR(volume(A, B, a, first), volume(A, B, b, second), 1e-9);
}

}  // namespace
}  // namespace bf
