// corticalColumns (shared/anatomy/cortical_columns.h) against analytic truth:
// between concentric spheres the Laplace streamlines are radial (ends along
// the start's direction, on the outer sphere, lengths the radius difference);
// between a folded bumpy sphere and its exact normal offset the columns stay
// close to the normals, and the offset distance is their length.  checkColumns
// must find no crossing and no fold on these, and must find the folds and the
// stray ends of deliberately broken columns.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "anatomy/cortical_columns.h"
#include "column_meshes.h"

namespace bf {
namespace {

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / 3.14159265358979323846;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1))];
}

void printStats(const char* name, const CorticalColumns& c, const ColumnCheck& k) {
  std::printf("%s: grid %dx%dx%d, %ld shell voxels, %d CG iterations (residual %.1e); rasterize %.3f s, solve %.3f s, "
              "trace %.3f s; fallbacks %d white + %d pial; end distance p95 %.2e max %.2e mm; length p50 %.3f mm; "
              "crossing white %d pial %d; folded %d + %d; fallbacks by cause: crossed start %d, too long %d, left grid %d, "
              "no gradient %d\n",
              name, c.gridDims[0], c.gridDims[1], c.gridDims[2], c.shellVoxels, c.iterations, c.relativeResidual,
              c.rasterizeSeconds, c.solveSeconds, c.traceSeconds, c.whiteFallbacks, c.pialFallbacks,
              k.p95EndDistanceMm, k.maxEndDistanceMm, k.lengthP50Mm, k.crossingWhite, k.crossingPial,
              k.foldedTriangles, k.foldedPialTriangles, c.fallbackCrossedStart, c.fallbackTooLong, c.fallbackLeftGrid,
              c.fallbackNoGradient);
}

TEST(CorticalColumns, ConcentricSpheresGiveRadialColumns) {
  const double r0 = 10, r1 = 13;
  const TriangleMesh white = test::octaSphere(5, r0), pial = test::octaSphere(5, r1);
  const auto result = corticalColumns(white, pial);
  ASSERT_TRUE(result) << result.message();
  const CorticalColumns& c = *result;
  ASSERT_EQ(c.whiteToPial.size(), white.vertices.size());
  ASSERT_EQ(c.pialToWhite.size(), pial.vertices.size());
  EXPECT_EQ(c.fallbacks, 0);
  EXPECT_LT(c.relativeResidual, 1e-4);
  std::vector<double> angles, lengthErrors;
  for (size_t v = 0; v < white.vertices.size(); ++v) {
    angles.push_back(angleDeg(white.vertices[v], c.whiteToPial[v]));
    // The mesh is inscribed in the sphere, so the true length lies between the chord depth and r1 - r0.
    lengthErrors.push_back(std::abs(c.whiteLengthMm[v] - (r1 - r0)));
  }
  for (size_t v = 0; v < pial.vertices.size(); ++v) angles.push_back(angleDeg(pial.vertices[v], c.pialToWhite[v]));
  const ColumnCheck k = checkColumns(white, pial, c);
  printStats("concentric spheres", c, k);
  std::printf("  angle to the radius p95 %.3f max %.3f deg; |length - 3| p95 %.3f max %.3f mm\n",
              percentile(angles, 0.95), percentile(angles, 1), percentile(lengthErrors, 0.95),
              percentile(lengthErrors, 1));
  EXPECT_LT(percentile(angles, 0.95), 1.5);
  EXPECT_LT(percentile(angles, 1), 3.0);
  EXPECT_LT(percentile(lengthErrors, 1), 0.1);  // the facets sit up to 0.06 mm inside the spheres
  EXPECT_LT(k.maxEndDistanceMm, 1e-6);
  EXPECT_EQ(k.crossingWhite, 0);
  EXPECT_EQ(k.crossingPial, 0);
  EXPECT_EQ(k.foldedTriangles, 0);
  EXPECT_EQ(k.foldedPialTriangles, 0);
}

TEST(CorticalColumns, FoldedShellColumnsFollowTheNormals) {
  const test::BumpySphere bumpy;
  const double d = 2;
  const TriangleMesh white = bumpy.mesh(6), pial = bumpy.offset(white, d);
  const auto result = corticalColumns(white, pial);
  ASSERT_TRUE(result) << result.message();
  const CorticalColumns& c = *result;
  EXPECT_EQ(c.fallbacks, 0);
  std::vector<double> angles, lengths;
  for (size_t v = 0; v < white.vertices.size(); ++v) {
    angles.push_back(angleDeg(c.whiteToPial[v] - white.vertices[v], bumpy.normal(white.vertices[v])));
    lengths.push_back(c.whiteLengthMm[v]);
  }
  const ColumnCheck k = checkColumns(white, pial, c);
  printStats("bumpy sphere offset", c, k);
  std::printf("  chord angle to the normal p50 %.2f p95 %.2f max %.2f deg; length p05 %.3f p50 %.3f p95 %.3f mm\n",
              percentile(angles, 0.5), percentile(angles, 0.95), percentile(angles, 1), percentile(lengths, 0.05),
              percentile(lengths, 0.5), percentile(lengths, 0.95));
  EXPECT_LT(percentile(angles, 0.95), 8.0);
  EXPECT_NEAR(percentile(lengths, 0.5), d, 0.1);
  EXPECT_LT(k.maxEndDistanceMm, 1e-6);
  EXPECT_EQ(k.crossingWhite, 0);
  EXPECT_EQ(k.crossingPial, 0);
  EXPECT_EQ(k.foldedTriangles, 0);
  EXPECT_EQ(k.foldedPialTriangles, 0);
}

// The checker must be able to fail: ends pushed off the pial, swapped ends (a fold), a chord through the white.
TEST(CorticalColumns, CheckerFindsBrokenColumns) {
  const TriangleMesh white = test::octaSphere(4, 10), pial = test::octaSphere(4, 13);
  CorticalColumns c;
  c.whiteToPial.resize(white.vertices.size());
  c.whiteToPialTriangle.assign(white.vertices.size(), -1);
  c.pialToWhite.resize(pial.vertices.size());
  c.pialToWhiteTriangle.assign(pial.vertices.size(), -1);
  c.whiteLengthMm.assign(white.vertices.size(), 3);
  // Exact radial columns: vertex directions are shared, so the ends are the other sphere's vertices.
  for (size_t v = 0; v < white.vertices.size(); ++v) c.whiteToPial[v] = pial.vertices[v];
  for (size_t v = 0; v < pial.vertices.size(); ++v) c.pialToWhite[v] = white.vertices[v];
  for (size_t t = 0; t < white.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      c.whiteToPialTriangle[white.triangles[t][k]] = static_cast<int>(t);
      c.pialToWhiteTriangle[pial.triangles[t][k]] = static_cast<int>(t);
    }
  ColumnCheck ok = checkColumns(white, pial, c);
  EXPECT_EQ(ok.foldedTriangles, 0);
  EXPECT_EQ(ok.crossingWhite + ok.crossingPial, 0);
  EXPECT_LT(ok.maxEndDistanceMm, 1e-9);

  CorticalColumns broken = c;
  const auto& t = white.triangles[0];
  std::swap(broken.whiteToPial[t[1]], broken.whiteToPial[t[2]]);  // turns the triangle's image over
  broken.whiteToPial[5] *= 1.1;                                     // 1.3 mm outside the pial
  broken.pialToWhite[7] = -white.vertices[7];                       // a chord through the whole sphere
  const ColumnCheck bad = checkColumns(white, pial, broken);
  EXPECT_GE(bad.foldedTriangles, 1);
  EXPECT_NEAR(bad.maxEndDistanceMm, 1.3, 0.05);
  EXPECT_GE(bad.crossingWhite, 1);
  EXPECT_GE(bad.crossingPial, 1);
}

TEST(CorticalColumns, RejectsInvalidInput) {
  TriangleMesh empty;
  const TriangleMesh s = test::octaSphere(2, 5);
  EXPECT_FALSE(corticalColumns(empty, s));
  ColumnOptions o;
  o.voxelMm = 0;
  const auto r = corticalColumns(s, s, o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.message().find("voxelMm"), std::string::npos);
}

}  // namespace
}  // namespace bf
