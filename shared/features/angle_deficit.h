// Angle deficit per vertex (thesis Chapter III-C, Figure 10): the discrete
// total Gaussian curvature of the vertex's star, 2 pi - sum of the incident
// corner angles at an interior vertex (Gauss-Bonnet: the deficits of a closed
// mesh sum to 2 pi chi).  At a boundary vertex the flat reference is pi, so the
// value is the boundary's turning (discrete geodesic curvature), pi - sum.
// Units: radians (integrated curvature, not curvature per area).
#pragma once

#include <vector>

#include "surfaces/mesh_adjacency.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

// #V radians.  Zero-area triangles contribute their (degenerate) angles as
// computed by atan2, which stays finite; isolated vertices get 0.
std::vector<double> angleDeficits(const TriangleMesh& mesh, const MeshAdjacency& adjacency);

}  // namespace bf
