// Measurement on real surfaces, skipped unless BF_COLUMNS_WHITE and
// BF_COLUMNS_PIAL name two meshes (e.g. Colin27's out/surfaces/{white,pial}.ply):
// TriangleBvh build and 1 M closest-point queries, then the columns of both
// surfaces with their checkColumns report.  Prints numbers; asserts only that
// the run succeeds, since the surfaces are not guaranteed nested.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "anatomy/cortical_columns.h"
#include "io/mesh_reader.h"
#include "surfaces/triangle_bvh.h"

namespace bf {
namespace {

double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1))];
}

TEST(ColumnsBench, RealSurfaces) {
  const char* w = std::getenv("BF_COLUMNS_WHITE");
  const char* p = std::getenv("BF_COLUMNS_PIAL");
  if (!w || !p) GTEST_SKIP() << "set BF_COLUMNS_WHITE and BF_COLUMNS_PIAL";
  auto white = io::readMesh(w);
  auto pial = io::readMesh(p);
  ASSERT_TRUE(white) << white.message();
  ASSERT_TRUE(pial) << pial.message();
  std::printf("white %zu V %zu T, pial %zu V %zu T\n", white->vertices.size(), white->triangles.size(),
              pial->vertices.size(), pial->triangles.size());
  using Clock = std::chrono::steady_clock;
  auto s = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  if (!std::getenv("BF_COLUMNS_SKIP_BVH")) {
    auto t0 = Clock::now();
    const TriangleBvh bvh(*pial);
    auto t1 = Clock::now();
    // 1 M queries: the white vertices (near the pial, in mesh order) moved by up to 1 mm at random.
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Eigen::Vector3d> q(1000000);
    for (size_t i = 0; i < q.size(); ++i)
      q[i] = white->vertices[i % white->vertices.size()] + Eigen::Vector3d(u(rng), u(rng), u(rng));
    // And 1 M near the pial: its vertices (mesh order) moved by up to 0.5 mm.
    std::vector<Eigen::Vector3d> nearPial(1000000);
    for (size_t i = 0; i < nearPial.size(); ++i)
      nearPial[i] = pial->vertices[i % pial->vertices.size()] + 0.5 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    auto n0 = Clock::now();
    double sumNear = 0;
    for (const auto& x : nearPial) sumNear += bvh.closestPoint(x).distance;
    std::printf("bvh: 1M closestPoint within 0.5 mm of pial vertices %.3f s (mean distance %.3f mm)\n",
                s(n0, Clock::now()), sumNear / nearPial.size());
    auto t2 = Clock::now();
    double sum = 0;
    for (const auto& x : q) sum += bvh.closestPoint(x).distance;
    auto t3 = Clock::now();
    int hits = 0;
    for (size_t i = 0; i < q.size(); ++i) hits += bvh.firstHit(q[i], q[i] + Eigen::Vector3d(0.3, 0.2, -0.1)).triangle >= 0;
    auto t4 = Clock::now();
    int in = 0;
    for (size_t i = 0; i < 100000; ++i) in += bvh.inside(q[i]);
    auto t5 = Clock::now();
    std::printf("bvh over the pial: build %.3f s; 1M closestPoint %.3f s (mean distance %.3f mm); 1M firstHit "
                "(0.37 mm segments) %.3f s (%d hits); 100k inside %.3f s (%d in)\n",
                s(t0, t1), s(t2, t3), sum / q.size(), s(t3, t4), hits, s(t4, t5), in);
  }
  ColumnOptions o;
  if (const char* v = std::getenv("BF_COLUMNS_VOXEL")) o.voxelMm = std::atof(v);
  if (const char* v = std::getenv("BF_COLUMNS_SHEET")) o.pialSheetVoxels = std::atof(v);
  if (const char* v = std::getenv("BF_COLUMNS_FARSTEP")) o.farStepMm = std::atof(v);
  auto t0 = Clock::now();
  auto c = corticalColumns(*white, *pial, o);
  auto t1 = Clock::now();
  ASSERT_TRUE(c) << c.message();
  std::printf("columns: %.2f s total; grid %dx%dx%d, %ld shell voxels, %d CG iterations (residual %.1e); "
              "rasterize %.2f s, solve %.2f s, trace %.2f s; fallbacks %d white + %d pial of %zu + %zu\n",
              s(t0, t1), c->gridDims[0], c->gridDims[1], c->gridDims[2], c->shellVoxels, c->iterations,
              c->relativeResidual, c->rasterizeSeconds, c->solveSeconds, c->traceSeconds, c->whiteFallbacks,
              c->pialFallbacks, white->vertices.size(), pial->vertices.size());
  auto t2 = Clock::now();
  const ColumnCheck k = checkColumns(*white, *pial, *c);
  auto t3 = Clock::now();
  std::printf("fallbacks by cause: crossed start %d, too long %d, left grid %d, no gradient %d\n",
              c->fallbackCrossedStart, c->fallbackTooLong, c->fallbackLeftGrid, c->fallbackNoGradient);
  // Folds among triangles whose three columns were all traced by the field.
  int tracedTriangles = 0, tracedFolded = 0;
  {
    CorticalColumns only = *c;
    TriangleMesh w2 = *white;
    w2.triangles.clear();
    for (const auto& t : white->triangles)
      if (!c->whiteFellBack[t[0]] && !c->whiteFellBack[t[1]] && !c->whiteFellBack[t[2]]) w2.triangles.push_back(t);
    tracedTriangles = static_cast<int>(w2.triangles.size());
    only.pialToWhite.clear();
    only.pialToWhiteTriangle.clear();
    tracedFolded = checkColumns(w2, *pial, only).foldedTriangles;
  }
  std::printf("white triangles with 3 traced columns: %d, of them folded %d\n", tracedTriangles, tracedFolded);
  std::vector<double> traced;
  for (size_t v = 0; v < c->whiteLengthMm.size(); ++v)
    if (!c->whiteFellBack[v]) traced.push_back(c->whiteLengthMm[v]);
  std::printf("check (%.2f s): end distance p95 %.2e max %.2e mm; length p50 %.3f p95 %.3f mm (traced only p50 "
              "%.3f); chords crossing white %d pial %d; folded white->pial %d of %zu, pial->white %d of %zu\n",
              s(t2, t3), k.p95EndDistanceMm, k.maxEndDistanceMm, k.lengthP50Mm, k.lengthP95Mm, pct(traced, 0.5),
              k.crossingWhite, k.crossingPial, k.foldedTriangles, white->triangles.size(), k.foldedPialTriangles,
              pial->triangles.size());
}

}  // namespace
}  // namespace bf
