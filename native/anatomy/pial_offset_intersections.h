// The offset pial surface (anatomy/pial_offset.h) made free of intersections:
// with itself (two pial sheets of a fold meeting) and with the white surface
// (a pial sheet through another part of the white), which the core's local
// prism test cannot see.  Tested with CGAL's exact predicates on the union of
// the two surfaces (reconstruct/self_intersection.h): all pial triangles
// against everything once, then only the triangles of the vertices that moved.
// The pial vertices of every intersecting pial triangle shrink (shrinkOffset:
// toward the white, along their columns) and the test runs again, until none
// is left or the rounds run out.  Shrinking only moves a pial vertex toward
// its white foot inside its own prism, so it cannot carry a triangle into a
// part of the shell it did not reach before.
#pragma once

#include "anatomy/pial_offset.h"
#include "core/result.h"

namespace bf {

struct OffsetIntersections {
  int firstTriangles = 0;  // intersecting pial triangles before the rounds
  int rounds = 0;
  int verticesShrunk = 0;  // distinct
  double seconds = 0;
};

// Fails when intersections are left after maxRounds (naming how many triangles), or on a CGAL failure; then
// `offset` holds the last state.
Result<OffsetIntersections> removeOffsetIntersections(const TriangleMesh& white, const MeshAdjacency& adjacency,
                                                      PialOffset& offset, const PialOffsetOptions& options = {},
                                                      int maxRounds = 40);

}  // namespace bf
