// Self-intersection test of a triangle mesh with CGAL's exact predicates, by
// the rule of Polygon_mesh_processing::does_self_intersect (triangles that
// meet other than in a shared edge or vertex; a degenerate triangle counts),
// on a box-intersection sweep split over the cores (self_intersection.cpp).
#pragma once

#include "core/result.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

// True when some pair of triangles intersects improperly, or some triangle is
// degenerate.  Fails only for a vertex index out of range.  Pairs sharing two
// vertices are treated as sharing that edge, which is what they do in a
// 2-manifold (the caller runs it once the surface is known to be one).
Result<bool> meshSelfIntersects(const TriangleMesh& mesh);

}  // namespace bf
