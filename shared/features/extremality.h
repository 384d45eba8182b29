// Extremality (thesis Chapter III-C, after Monga & Benayoun 1995, "Using
// partial derivatives of 3D images to extract typical surface features"):
// e_max = directional derivative of k1 along its direction t1, e_min = of k2
// along t2.  Zeros of e_max on protrusions are crest points, zeros of e_min on
// depressions valley points (features/extremal_points.h).
//
// Estimate: at each vertex, in the frame (t1, t2, n) of the curvature fit, a
// least-squares fit of k(y_j) - k(p) = g.x_j + 1/2 x_j^T G x_j to the same
// neighbourhood as the curvatures, for k = k1 and for k = k2 (one normal
// matrix, two right-hand sides).  This is the thesis's finite difference
// "k(p + lambda t) - k(p)" taken over the whole ring instead of the single
// nearest vertex, which on irregular meshes is much less noisy; the quadratic
// term removes the O(lambda) bias of a one-sided difference and gives the second
// derivative the extremal-point search needs.
//
// t1 and t2 are lines, not vectors: e_max and e_min change sign with the
// stored direction1 / direction2 (their zeros and the second derivatives do not).
#pragma once

#include <vector>

#include "core/result.h"
#include "features/principal_curvatures.h"
#include "features/vertex_neighbourhood.h"
#include "surfaces/mesh_adjacency.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct Extremality {
  std::vector<double> eMax;      // #V, dk1/dt1 along direction1 (1/mm^2)
  std::vector<double> eMin;      // #V, dk2/dt2 along direction2 (1/mm^2)
  std::vector<double> eMaxRate;  // #V, d^2 k1 / dt1^2 (1/mm^3): < 0 at a maximum of k1 across a crest
  std::vector<double> eMinRate;  // #V, d^2 k2 / dt2^2 (1/mm^3): > 0 at a minimum of k2 across a valley
};

// `curvatures` from principalCurvatures on the same mesh.  Vertices whose
// neighbourhood cannot carry the 5-parameter fit get 0 (never NaN).
Result<Extremality> extremality(const TriangleMesh& mesh, const MeshAdjacency& adjacency,
                                const PrincipalCurvatures& curvatures, const NeighbourhoodOptions& neighbourhood = {});

}  // namespace bf
