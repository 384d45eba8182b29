// Self-intersection test of a triangle mesh with CGAL's exact predicates
// (Polygon_mesh_processing::does_self_intersect: triangles that meet other
// than in a shared edge or vertex, degenerate triangles included).
#pragma once

#include "core/result.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

// True when some pair of triangles intersects improperly.  Fails when the mesh
// is not a combinatorial 2-manifold (CGAL's Surface_mesh cannot hold it).
Result<bool> meshSelfIntersects(const TriangleMesh& mesh);

}  // namespace bf
