// Error statistics of estimated principal curvatures against analytic truth
// (tests of shared/features).  Errors are relative to the local curvature
// scale s = max(|k1*|, |k2*|) of the truth: |k - k*| / s, |H - H*| / s,
// |K - K*| / s^2 (on a sphere these are plain relative errors; on a saddle,
// where H* passes through 0, they stay meaningful).  Direction error: the
// angle between the estimated and the true k1 direction, modulo the sign,
// where the truth is not near an umbilic (|k1* - k2*| > 0.1 s).  Vertices within
// `boundaryRings` edges of a mesh boundary are left out.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "feature_meshes.h"
#include "features/principal_curvatures.h"
#include "surfaces/mesh_adjacency.h"

namespace bf::test {

struct ErrorStats {
  double k1p50 = 0, k1p95 = 0, k2p50 = 0, k2p95 = 0, hp50 = 0, hp95 = 0, kp50 = 0, kp95 = 0, dirP50 = 0, dirP95 = 0;
  int vertices = 0, directionVertices = 0;
};

inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// Edge distance of every vertex to the nearest boundary vertex (large when closed).
inline std::vector<int> boundaryDistance(const MeshAdjacency& adj) {
  const int n = static_cast<int>(adj.boundary.size());
  std::vector<int> dist(n, 1 << 29), queue;
  for (int v = 0; v < n; ++v)
    if (adj.boundary[v]) {
      dist[v] = 0;
      queue.push_back(v);
    }
  for (size_t h = 0; h < queue.size(); ++h)
    for (const int* w = adj.neighboursBegin(queue[h]); w != adj.neighboursEnd(queue[h]); ++w)
      if (dist[*w] > dist[queue[h]] + 1) {
        dist[*w] = dist[queue[h]] + 1;
        queue.push_back(*w);
      }
  return dist;
}

inline ErrorStats curvatureErrors(const TestSurface& s, const MeshAdjacency& adj, const PrincipalCurvatures& pc,
                                  int boundaryRings) {
  const std::vector<int> dist = boundaryDistance(adj);
  std::vector<double> e1, e2, eh, ek, ed;
  for (size_t v = 0; v < s.mesh.vertices.size(); ++v) {
    if (dist[v] <= boundaryRings) continue;
    const SurfaceTruth t = s.truth(static_cast<int>(v));
    const double scale = std::max(std::abs(t.k1), std::abs(t.k2));
    e1.push_back(std::abs(pc.k1[v] - t.k1) / scale);
    e2.push_back(std::abs(pc.k2[v] - t.k2) / scale);
    eh.push_back(std::abs(0.5 * (pc.k1[v] + pc.k2[v]) - 0.5 * (t.k1 + t.k2)) / scale);
    ek.push_back(std::abs(pc.k1[v] * pc.k2[v] - t.k1 * t.k2) / (scale * scale));
    if (std::abs(t.k1 - t.k2) > 0.1 * scale) {
      const Eigen::Vector3d d(pc.direction1[3 * v], pc.direction1[3 * v + 1], pc.direction1[3 * v + 2]);
      ed.push_back(std::acos(std::min(1.0, std::abs(d.dot(t.d1)))) * 180.0 / M_PI);
    }
  }
  ErrorStats r;
  r.vertices = static_cast<int>(e1.size());
  r.directionVertices = static_cast<int>(ed.size());
  r.k1p50 = percentile(e1, 0.5), r.k1p95 = percentile(e1, 0.95);
  r.k2p50 = percentile(e2, 0.5), r.k2p95 = percentile(e2, 0.95);
  r.hp50 = percentile(eh, 0.5), r.hp95 = percentile(eh, 0.95);
  r.kp50 = percentile(ek, 0.5), r.kp95 = percentile(ek, 0.95);
  r.dirP50 = percentile(ed, 0.5), r.dirP95 = percentile(ed, 0.95);
  return r;
}

// One row of the accuracy table (percent and degrees) of tools/bench/curvature_accuracy.cpp.
inline void printErrorRow(const std::string& label, const ErrorStats& e) {
  // Scientific notation: higher-order fits reach 1e-4 % and would print as 0.00.
  std::printf("| %-34s | %6d | %.2e / %.2e | %.2e / %.2e | %.2e / %.2e | %.2e / %.2e | %.2e / %.2e |\n",
              label.c_str(), e.vertices, 100 * e.k1p50, 100 * e.k1p95, 100 * e.k2p50, 100 * e.k2p95, 100 * e.hp50,
              100 * e.hp95, 100 * e.kp50, 100 * e.kp95, e.dirP50, e.dirP95);
}

}  // namespace bf::test
