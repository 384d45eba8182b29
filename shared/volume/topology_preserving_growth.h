// Topology-preserving region growing: a solid grows into a candidate set by
// adding only simple points (26/6 digital topology), most trusted voxels
// first.  Because every step adds a simple point, a seed that is a
// topological ball stays a ball — one component, no cavity, no handle — by
// construction, whatever the candidate set's defects.  Handles and cavities
// of the candidate set are cut at the voxels the growth reaches last (the
// least trusted ones).  This is the idea of Mangin et al. (1995) "From 3D MR
// images to structural representations of the cortex topography using
// topology preserving deformations" and of the homotopic region growing in
// Bazin & Pham (2007), "Topology-preserving tissue classification of MR
// brain images".
#pragma once

#include <cstdint>
#include <vector>

#include "core/result.h"
#include "volume/volume.h"

namespace bf {

struct GrowthStats {
  int64_t seedVoxels = 0;
  int64_t added = 0;
  int64_t candidates = 0;       // candidate voxels not in the seed
  int64_t rejected = 0;         // candidates left out to preserve topology
  int64_t simpleTests = 0;
};

// Grow `object` (1 = inside) into `candidates` (1 = allowed).  `priority`
// has one value per voxel (lower = added earlier; only read at candidates).
// Voxels on the grid border are never added (their neighbourhood is
// incomplete).  Fails if priority has the wrong size.
Result<GrowthStats> growPreservingTopology(MaskVolume& object, const MaskVolume& candidates,
                                           const std::vector<uint16_t>& priority, const Progress& progress = {});

}  // namespace bf
