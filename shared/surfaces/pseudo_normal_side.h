// The side of a closed, outward-oriented triangle mesh a point lies on, from
// its closest point on the mesh: the sign of (p - c) . N, where N is the
// pseudo-normal of the feature that holds c — the face's normal, the sum of an
// edge's two face normals, or a vertex's angle-weighted normal (Baerentzen and
// Aanaes 2005, "Signed distance computation using the angle weighted
// pseudonormal", IEEE TVCG 11(3)).  For a closed 2-manifold it is the exact
// side wherever c is held by one feature; it costs one dot product after the
// closest-point query, where a winding number or a ray sums over every sheet
// of a folded cortex near the point (TriangleBvh::inside: ~0.3 ms a point
// within 0.5 mm of Colin27's pial surface, against ~3 us for this).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "surfaces/mesh_adjacency.h"
#include "surfaces/triangle_bvh.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

class PseudoNormalSide {
 public:
  // `mesh` closed and outward oriented; it must outlive this.  The normals are those of the positions at
  // construction or at the last update().
  PseudoNormalSide(const TriangleMesh& mesh, const MeshAdjacency& adjacency);
  // The mesh's vertices moved (same triangles): recompute the normals.
  void update();

  // +1 inside, -1 outside; 0 undecided: p on the surface (within `onMm`), a degenerate feature, or (p - c)
  // nearly tangent to it, where the caller asks TriangleBvh::inside.  `c` is `mesh`'s closest point to p.
  int side(const Eigen::Vector3d& p, const ClosestPoint& c, double onMm = 1e-9) const;

 private:
  // The triangle across edge (a, b) of triangle t; -1 on a boundary.
  int across(int t, int a, int b) const;

  const TriangleMesh& mesh_;
  const MeshAdjacency& adjacency_;
  std::vector<Eigen::Vector3d> faceNormals_, vertexNormals_;  // unit (zero where degenerate), angle-weighted sums
};

}  // namespace bf
