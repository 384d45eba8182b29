// Nesting of two closed surfaces: does the inner one (white) lie inside the
// outer one (pial), and by how much?  The cortex between them is the
// finite-element model's domain, so the two must not cross; where they share
// their boundary (outside the neocortex) they may touch.  Checked on every
// `brainforest build` (report `surfaces.nesting`).
//
// Per inner vertex: the distance to the outer surface (closest point on an
// AABB tree of its triangles), signed by CGAL's Side_of_triangle_mesh
// (vertical ray casting with exact predicates, a random ray when the first
// is degenerate): positive inside, negative outside, zero on it.  Crossing:
// does any inner triangle meet an outer one (CGAL's exact Triangle_3
// intersection predicate on the same tree, the pairwise test of
// PMP::do_intersect)?  Only triangles whose vertices lie nearer the outer
// surface than their longest edge can meet it, so only those are tested.
#pragma once

#include <cstdint>
#include <vector>

#include "core/json.h"
#include "core/result.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct SurfaceNesting {
  int vertices = 0;  // inner vertices counted (masked ones)
  int outside = 0;   // of them, outside the outer surface by more than the tolerance
  int on = 0;        // within the tolerance of it (either side)
  // Signed distances of the counted vertices to the outer surface, mm:
  // smallest, 1st percentile, median (positive inside).
  double minMm = 0, p1Mm = 0, medianMm = 0;
  bool surfacesIntersect = false;  // some tested inner triangle meets an outer triangle
  int crossingTriangles = 0;       // tested inner triangles that meet the outer surface
};

// `inner`, `outer`: closed triangle meshes (outer: a closed 2-manifold, as
// Side_of_triangle_mesh needs), world mm.  `innerMask`: #V(inner) flags, or
// empty for all: only vertices with flag 1 are counted and only triangles
// whose three vertices are flagged are tested for crossing.  A vertex within
// `onToleranceMm` of the outer surface counts as on it, not outside.
// Fails when a mesh is invalid (triangle_mesh.h), the outer one is not a
// closed manifold, or the mask has the wrong size.  Runs on all cores.
Result<SurfaceNesting> measureNesting(const TriangleMesh& inner, const TriangleMesh& outer,
                                      const std::vector<uint8_t>& innerMask = {}, double onToleranceMm = 1e-4);

// {"vertices", "outside", "on", "min_mm", "p1_mm", "median_mm", "surfaces_intersect",
//  "crossing_triangles"}.
Json nestingJson(const SurfaceNesting& nesting);

}  // namespace bf
