// Self-intersection test of a triangle mesh with CGAL's exact predicates, by
// the rule of Polygon_mesh_processing::does_self_intersect (triangles that
// meet other than in a shared edge or vertex; a degenerate triangle counts),
// on a box-intersection sweep split over the cores (self_intersection.cpp).
#pragma once

#include <cstdint>
#include <vector>

#include "core/result.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

// The answer has its own type so that it cannot be read as the Result's "ok":
// a bool inside a Result<bool> could be.
enum class SelfIntersection { none, found };

// found when some pair of triangles intersects improperly, or some triangle is
// degenerate.  Fails only for a vertex index out of range.  Pairs sharing two
// vertices are treated as sharing that edge, which is what they do in a
// 2-manifold (the caller runs it once the surface is known to be one).
Result<SelfIntersection> meshSelfIntersects(const TriangleMesh& mesh);

// The triangles that intersect improperly (same rule), among the pairs with at least one triangle flagged in
// `flagged` (#T), sorted, each once (degenerate flagged triangles included): on a mesh that was free of
// self-intersections before some vertices moved, the triangles of the moved vertices are the only ones that can
// meet anything new, so flagging them finds every new intersection at the cost of those few.
// `others` (#T flags, or empty for all): the triangles the flagged ones are tested against, when the caller knows
// which can be near them.
// `near` (optional): set to the triangles whose boxes come near (share a grid cell with) a flagged triangle's box
// grown by `reachMm`: the only ones a later call needs as `others` while the flagged triangles' vertices stay
// within `reachMm` of where they are now (the nesting repair moving vertices back step by step).
Result<std::vector<int>> selfIntersectingTriangles(const TriangleMesh& mesh, const std::vector<uint8_t>& flagged,
                                                   const std::vector<uint8_t>& others = {},
                                                   std::vector<int>* near = nullptr, double reachMm = 0);

}  // namespace bf
