// The white surface pulled inside the pial one where the two cross or touch.
// Where the segmentation's two solids share their boundary (the medial cut
// through the corpus callosum, diencephalon and brainstem; spots of missing
// grey matter) their contours coincide and the two independent
// reconstructions weave through each other by fractions of a millimetre
// (Colin27: ~2.6 % of the white vertices outside the pial surface).  The cortex
// between the surfaces is the model's domain, so each offending white vertex
// is moved to `marginMm` inside the pial surface along the pial's inward
// normal at its closest point, and the nesting is measured again, until none
// offends; the white surface's connectivity is kept and its self-intersection
// re-checked, so the reconstruction's closed-manifold guarantees still hold.
#pragma once

#include "anatomy/surface_nesting.h"
#include "core/result.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct NestingRepair {
  SurfaceNesting before, after;  // of the whole white surface (summaries; no per-vertex arrays)
  int rounds = 0;
  int verticesMoved = 0;           // distinct vertices moved
  double maxDisplacementMm = 0;
  bool selfIntersectionFree = false;  // of the repaired white surface
};

// Moves white vertices (in place) that are outside the pial surface, within marginMm inside it, or on a
// triangle crossing it.  Refuses (leaving `white` as it was) when more than maxOffendingFraction of the white
// vertices offend: that is not a seam but the wrong surfaces (swapped, or another subject's).  Fails, naming the
// guarantee, when maxRounds do not nest the surfaces or the repaired white surface self-intersects.
Result<NestingRepair> repairNesting(TriangleMesh& white, const TriangleMesh& pial, double marginMm = 0.05,
                                    int maxRounds = 4, double maxOffendingFraction = 0.1);

}  // namespace bf
