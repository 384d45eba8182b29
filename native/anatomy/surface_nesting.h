// Nesting of two closed surfaces: does the inner one (white) lie inside the
// outer one (pial), and by how much?  The cortex between them is the
// finite-element model's domain, so the two must not cross; where they share
// their boundary (outside the neocortex) they may touch.  Checked on every
// `brainforest build` (report `surfaces.nesting`).
//
// Per inner vertex: the distance to the outer surface (closest point on an
// AABB tree of its triangles), signed by the ray casting of CGAL's
// Side_of_triangle_mesh (a vertical ray counted with exact predicates, a
// random ray when the first is degenerate; cast only from vertices whose side
// does not follow from a neighbour's distance ball): positive inside,
// negative outside, zero on it.  Crossing:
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
  // Per inner vertex (#V, 0 where not counted): the signed distance, and 1 on a triangle that meets the outer
  // surface; filled only when asked for (the nesting repair needs them).
  std::vector<double> signedDistanceMm;
  std::vector<uint8_t> onCrossingTriangle;
  std::vector<uint8_t> crossingTriangle;  // per inner triangle (#T): 1 where it meets the outer surface
};

// `inner`, `outer`: triangle meshes, world mm; `outer` closed and oriented
// (every edge in two triangles, once each way), as ray casting needs.  `innerMask`: #V(inner) flags, or
// empty for all: only vertices with flag 1 are counted and only triangles
// whose three vertices are flagged are tested for crossing.  A vertex within
// `onToleranceMm` of the outer surface counts as on it, not outside.
// Touching counts as meeting (`surfacesIntersect`).  Fails when a mesh is
// invalid (triangle_mesh.h), the outer one is not closed and oriented, or the
// mask has the wrong size.  The distances run on all cores; Colin27 (1.07 M
// white vertices against 1 M pial ones) takes about 9 s on two.
Result<SurfaceNesting> measureNesting(const TriangleMesh& inner, const TriangleMesh& outer,
                                      const std::vector<uint8_t>& innerMask = {}, double onToleranceMm = 1e-4,
                                      bool perVertex = false);

// The summary of a per-vertex measurement (perVertex = true) over the vertices flagged in `mask` (#V, or empty
// for all) and the triangles whose three vertices are flagged: what measureNesting with that mask gives, without
// measuring again.  The per-vertex arrays are not copied.
SurfaceNesting restrictNesting(const SurfaceNesting& perVertex, const TriangleMesh& inner,
                               const std::vector<uint8_t>& mask = {}, double onToleranceMm = 1e-4);

// {"vertices", "outside", "on", "min_mm", "p1_mm", "median_mm", "surfaces_intersect",
//  "crossing_triangles"}.
Json nestingJson(const SurfaceNesting& nesting);

}  // namespace bf
