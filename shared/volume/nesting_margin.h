// A margin between two nested solids: the inner solid (white) is pulled back,
// by simple points only, from every place where it touches the outer solid's
// boundary (pial), so that it lies at least one voxel inside it.
//
// Why: the pial solid is grown from the white one (topology_preserving_growth.h),
// so where there is no grey matter — the medial cut through the corpus
// callosum and diencephalon, around the ventricles, at deep grey — the two
// solids share boundary voxels.  Their iso-surfaces then coincide there, and
// the two surfaces, reconstructed independently from their own contours,
// cross each other by fractions of a millimetre (Colin27: 2.6 % of the white
// vertices outside the pial surface before this step).
//
// The margin is taken in 6-adjacency: no inner voxel is face-adjacent to a
// voxel outside the outer solid.  That is enough to separate the 0.5
// iso-surfaces of the trilinear interpolations of the two masks (what the
// contour stage cuts): where the inner one is at 0.5, the interpolation's
// support (a cell, a face or an edge of the voxel grid) holds an inner and a
// non-inner corner; an edge joins 6-adjacent voxels, and a face or cell whose
// corners are all inner or exterior has two 6-adjacent corners of the two
// kinds, so the support always holds a ribbon corner and the outer
// interpolation is strictly larger there.
//
// Each removal is a simple point for the (26, 6) pair (Bertrand & Malandain
// 1994, volume/digital_topology.h), so the inner solid keeps its topology
// (a ball stays a ball) — the thinning step of homotopic skeletonization
// (Bertrand 1995, "A parallel thinning algorithm for medial surfaces"),
// restricted to the voxels that break the margin.  A voxel that is not simple
// (a white strand one voxel thick) is left and counted.
#pragma once

#include <cstdint>

#include "core/result.h"
#include "volume/volume.h"

namespace bf {

struct NestingMarginStats {
  int64_t touching = 0;  // inner voxels breaking the margin before
  int64_t removed = 0;   // simple points removed from the inner solid
  int64_t left = 0;      // inner voxels still breaking the margin (not simple)
  int passes = 0;
};

// Inner voxels that are outside `outer` or 6-adjacent to a voxel outside it
// (voxels beyond the grid are outside).  Fails when the grids differ.
Result<int64_t> countNestingMarginViolations(const MaskVolume& inner, const MaskVolume& outer);

// `outer`'s voxels at least one voxel inside it: those whose six face
// neighbours are all in `outer` (the 6-erosion; beyond the grid is outside).
// The inner solid may grow into these without breaking the margin (the
// well-composed repair after the carving uses it as its `mayAdd`).
MaskVolume nestingMarginInterior(const MaskVolume& outer);

// Removes from `inner`, by simple points, its voxels that break the margin
// to `outer`, in passes until a pass removes none.  `inner` is expected to
// lie inside `outer` (the count of `left` says how far it does not).
// Voxels on the grid border are left as they are (incomplete neighbourhood).
// Fails when the grids differ.
Result<NestingMarginStats> carveNestingMargin(MaskVolume& inner, const MaskVolume& outer);

}  // namespace bf
