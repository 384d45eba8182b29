// Taubin's λ|μ smoothing (Taubin 1995, "A signal processing approach to fair
// surface design"): alternate shrinking (λ > 0) and inflating (μ < -λ)
// umbrella-operator steps, a low-pass filter on the mesh that removes detail
// shorter than a few edges per pass without the shrinkage of plain Laplacian
// smoothing.  The anatomy stage measures sulcal depth and curvature on such a
// copy, so that the 0.7 mm terraces of a section-based reconstruction do not
// pass for folds; the connectivity (and so every per-vertex array) is the
// input's.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "surfaces/mesh_adjacency.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct TaubinOptions {
  int iterations = 20;  // λ|μ pairs
  double lambda = 0.5;
  double mu = -0.53;  // pass-band k_pb = 1/λ + 1/μ ≈ 0.11
};

// Smoothed vertex positions (#V).  Umbrella weights (uniform over the
// neighbours), isolated vertices stay put.  O(iterations · #E), on every core.
std::vector<Eigen::Vector3d> taubinSmoothing(const TriangleMesh& mesh, const MeshAdjacency& adjacency,
                                             const TaubinOptions& options = {});

}  // namespace bf
