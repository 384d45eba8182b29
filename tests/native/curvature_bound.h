// Cramér–Rao lower bound on the variance of the mean curvature that any
// unbiased estimator can reach from a vertex's neighbourhood of a noisy test
// surface (tests of shared/features and tools/bench/curvature.py).
//
// Model (the one every local quadric fit assumes, and exact up to the
// surface's cubic terms): in the true frame at the clean vertex p (truth
// normal n, tangents d1, d2), the vertex and its neighbours are observed at
// heights  d_j = c0 + a u_j + b v_j + 1/2 (A u_j^2 + 2 B u_j v_j + C v_j^2) + e_j
// with e_j ~ N(0, sigma^2) independent (addNormalNoise moves every vertex
// along its true normal, so (u_j, v_j) are exact up to sigma times the
// normals' tilt).  c0 (p's own displacement) and the slopes a, b (the unknown
// tangent plane) are nuisance parameters; H = -(A + C) / 2 at (0, 0) in our
// sign convention (principal_curvatures.h).  The Fisher information of
// theta = (c0, a, b, A, B, C) is X^T X / sigma^2 with the rows of X
// (1, u, v, u^2 / 2, u v, v^2 / 2), so
//     Var(H_hat) >= sigma^2 g^T (X^T X)^-1 g,  g = (0, 0, 0, -1/2, 0, -1/2),
// for every unbiased estimator of H from these heights, linear or not
// (Rao 1945, Cramér 1946).  Least squares on the same points attains it:
// the measure of an estimator's efficiency at equal neighbourhood.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "feature_meshes.h"
#include "features/vertex_neighbourhood.h"
#include "surfaces/mesh_adjacency.h"

namespace bf::test {

// Standard deviation (1/mm) of the bound at each vertex, with the
// neighbourhood that `options` collects on s.mesh (it depends only on the
// connectivity, so the noisy and the clean mesh give the same one).
inline std::vector<double> meanCurvatureBound(const TestSurface& s, const MeshAdjacency& adjacency,
                                              const NeighbourhoodOptions& options, double sigma) {
  NeighbourhoodCollector collector(s.mesh, adjacency, options);
  std::vector<int> nb;
  std::vector<double> sd(s.mesh.vertices.size(), 0.0);
  for (int v = 0; v < static_cast<int>(s.mesh.vertices.size()); ++v) {
    collector.collect(v, nb);
    const SurfaceTruth t = s.truth(v);
    Eigen::Matrix<double, 6, 6> info = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> row;
    row << 1, 0, 0, 0, 0, 0;  // p itself, at (0, 0)
    info += row * row.transpose();
    for (int w : nb) {
      const Eigen::Vector3d x = s.clean[w] - s.clean[v];
      const double u = x.dot(t.d1), vv = x.dot(t.d2);
      row << 1, u, vv, 0.5 * u * u, u * vv, 0.5 * vv * vv;
      info += row * row.transpose();
    }
    Eigen::Matrix<double, 6, 1> g;
    g << 0, 0, 0, -0.5, 0, -0.5;
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(info);
    sd[v] = sigma * std::sqrt(std::max(0.0, g.dot(ldlt.solve(g))));
  }
  return sd;
}

}  // namespace bf::test
