// The white surface pulled inside the pial one; see nesting_repair.h.
#include "anatomy/nesting_repair.h"

#include <algorithm>
#include <cstdio>

#include <Eigen/Geometry>

#include "reconstruct/self_intersection.h"
#include "surfaces/triangle_bvh.h"

namespace bf {

Result<NestingRepair> repairNesting(TriangleMesh& white, const TriangleMesh& pial, double marginMm, int maxRounds,
                                    double maxOffendingFraction) {
  using R = Result<NestingRepair>;
  NestingRepair repair;
  const TriangleBvh pialTree(pial);
  const TriangleMesh original = white;
  std::vector<uint8_t> moved(white.vertices.size(), 0);
  for (int round = 0;; ++round) {
    auto n = measureNesting(white, pial, {}, 1e-4, true);
    if (!n) return R::failFrom(*&n);
    std::vector<int> offending;
    for (size_t v = 0; v < white.vertices.size(); ++v)
      if (n->signedDistanceMm[v] < marginMm || n->onCrossingTriangle[v]) offending.push_back(static_cast<int>(v));
    SurfaceNesting summary = *n;
    summary.signedDistanceMm.clear();
    summary.onCrossingTriangle.clear();
    if (round == 0) {
      repair.before = summary;
      if (offending.size() > maxOffendingFraction * white.vertices.size()) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "%zu of %zu white vertices are outside or within %.2f mm of the pial surface",
                      offending.size(), white.vertices.size(), marginMm);
        return R::fail(buf);
      }
    }
    repair.after = summary;
    if ((summary.outside == 0 && !summary.surfacesIntersect && summary.on == 0) || offending.empty()) break;
    if (round == maxRounds) {
      white = original;
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    "nesting repair: after %d rounds %d white vertices are still outside the pial surface and %d white "
                    "triangles cross it",
                    maxRounds, summary.outside, summary.crossingTriangles);
      return R::fail(buf);
    }
    repair.rounds = round + 1;
    // Each round goes a little deeper, so that vertices moved onto a fold of the pial come off it.
    const double depth = marginMm * (1.5 + round);
    for (int v : offending) {
      const ClosestPoint cp = pialTree.closestPoint(white.vertices[v]);
      if (cp.triangle < 0) continue;
      const auto& t = pial.triangles[cp.triangle];
      Eigen::Vector3d normal = (pial.vertices[t[1]] - pial.vertices[t[0]]).cross(pial.vertices[t[2]] - pial.vertices[t[0]]);
      if (!(normal.norm() > 0)) continue;
      normal.normalize();
      // Outside, on or near the pial: to `depth` inside it; deeper inside but on a triangle that crosses it
      // (a fold of the pial through the white): `depth` further in.
      const Eigen::Vector3d target =
          n->signedDistanceMm[v] < marginMm ? Eigen::Vector3d(cp.point - depth * normal)
                                            : Eigen::Vector3d(white.vertices[v] - marginMm * normal);
      white.vertices[v] = target;
      moved[v] = 1;
    }
  }
  for (size_t v = 0; v < white.vertices.size(); ++v)
    if (moved[v]) {
      ++repair.verticesMoved;
      repair.maxDisplacementMm = std::max(repair.maxDisplacementMm, (white.vertices[v] - original.vertices[v]).norm());
    }
  if (repair.verticesMoved > 0) {
    auto self = meshSelfIntersects(white);
    if (!self) {
      white = original;
      return R::fail("nesting repair: self-intersection check: " + self.message());
    }
    repair.selfIntersectionFree = !*self;
    if (*self) {
      white = original;
      return R::fail("nesting repair: the repaired white surface would intersect itself (guarantee "
                     "self_intersection_free)");
    }
  } else {
    repair.selfIntersectionFree = true;  // unchanged: the reconstruction checked it
  }
  return repair;
}

}  // namespace bf
