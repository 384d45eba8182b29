// The white and pial surfaces pushed apart where they cross or touch.
// Where the segmentation's two solids share their boundary (the medial cut
// through the corpus callosum, diencephalon and brainstem; spots of missing
// grey matter) their contours coincide and the two independent
// reconstructions weave through each other by fractions of a millimetre
// (Colin27: ~2.6 % of the white vertices outside the pial surface, and pial
// dents up to 1.5 mm deep into the white solid, which no move of the white's
// vertices alone can clear).  The cortex between the surfaces is the model's
// domain, so both are mended, each against the other's closest point: a white
// vertex outside, on or within `marginMm` of the pial surface goes to a depth
// inside it along the pial's inward normal there, a pial vertex inside or on
// the white surface to that depth outside it along the white's outward
// normal, and a vertex of a triangle that crosses the other surface steps
// that depth along the same normal.  The depth grows each round (1.5, 2.5,
// ... times the margin, at most 4), a step is at most 0.25 mm (a sheet
// retracting moves as a whole, its deepest vertices not leaping over the
// others) and the ring around each moved vertex follows by half its move.
// A move that would make a surface meet itself is halved, four times, then
// undone (CGAL's exact triangle predicates, reconstruct/self_intersection.h),
// so the reconstruction's guarantees (closed, manifold, self-intersection
// free) still hold; what the rounds cannot clear is left for the caller to
// report.  Measured on one TriangleBvh per surface, refitted after each
// round's moves: distances by closest point, the side by the closest
// feature's angle-weighted pseudo-normal (surfaces/pseudo_normal_side.h; a
// winding number where it cannot tell), crossings by every edge of either
// surface against the other's triangles (two triangles that meet have an edge
// of one through the other).  The rounds after the first re-measure only the
// vertices near something that moved: a distance to a surface changes only
// where it moved.  On Colin27 the repair takes ~18 s on two cores (CGAL's
// ray casting and a tree rebuilt per round took ~85 s).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "anatomy/surface_nesting.h"
#include "core/result.h"
#include "surfaces/triangle_bvh.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct NestingRepair {
  // The white surface against the pial one before and after (whole surfaces; per vertex and per triangle, as
  // measureNesting fills them when asked, so that a region's summary can be drawn with restrictNesting).
  SurfaceNesting before, after;
  int pialInsideBefore = 0;  // pial vertices inside the white solid or within the tolerance of it, before
  int rounds = 0;
  int whiteVerticesMoved = 0, pialVerticesMoved = 0;  // distinct vertices moved
  double maxWhiteDisplacementMm = 0, maxPialDisplacementMm = 0;
  bool selfIntersectionFree = false;  // both surfaces, after
  double measureSeconds = 0, moveSeconds = 0, foldSeconds = 0;  // where the time went (the rounds)
  // The trees of the two surfaces as repaired (refitted after the last moves; they refer to the caller's meshes,
  // which must outlive them), for the caller's next queries.
  std::shared_ptr<const TriangleBvh> whiteTree, pialTree;
};

// Moves vertices of both surfaces (in place) until no white vertex is outside, on or within marginMm of the pial
// surface and no white triangle crosses it, or maxRounds have run; what is left is in `after` (the caller decides
// which region must be clean; on Colin27 4 rounds leave ~0.1 % of the neocortex's white vertices offending and
// more rounds barely fewer).  Refuses, leaving both as they were, when more than maxOffendingFraction of the
// white vertices offend at first (not a seam but the wrong surfaces: swapped, or another subject's), or when a
// repaired surface would intersect itself (guarantee self_intersection_free).
// Only white vertices within three rings of `whiteRegion` (#V flags; empty for all) and the pial vertices near
// them move: the neocortex, where elements will be.
Result<NestingRepair> repairNesting(TriangleMesh& white, TriangleMesh& pial, const std::vector<uint8_t>& whiteRegion = {},
                                    double marginMm = 0.05, int maxRounds = 4, double maxOffendingFraction = 0.1);

}  // namespace bf
