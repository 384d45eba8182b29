// Makes a binary solid well-composed by flipping simple points, so that its
// iso-surfaces have its digital topology.
//
// A set is well-composed (Latecki, Eckhardt & Rosenfeld 1995, "Well-composed
// sets", CVIU 61; Latecki 1997 for 3D) when no 2x2 square holds a
// checkerboard (two voxels meeting only along an edge, the other two of the
// other kind) and no 2x2x2 cube holds two voxels of one kind at opposite
// corners with the other six of the other kind.  Then 6- and 26-connectivity
// agree, the boundary of the union of its cubes is a 2-manifold, and the 0.5
// iso-surface of the trilinear interpolation of the mask — what marching
// cubes and the contour stage's sections see — has the set's topology.  The
// segmentation makes the solids balls in (26, 6) topology; without this step
// their iso-surfaces split at edge- and vertex-only contacts (Colin27 pial:
// 64 components and total genus 54 for a digital ball).
//
// Each critical configuration is resolved by adding or removing one of its
// voxels that is a simple point (Bertrand & Malandain 1994, the same test as
// the growth), so components, cavities and tunnels never change; this is the
// simple-point variant of Siqueira et al. (2008), "Topology-preserving
// repairing of digital images" / Stelldinger et al. 2007.  Passes repeat
// while any flip happens.
#pragma once

#include <cstdint>

#include "core/result.h"
#include "volume/volume.h"

namespace bf {

struct WellComposedOptions {
  const MaskVolume* mayAdd = nullptr;    // voxels that may join (nullptr: any)
  const MaskVolume* mustKeep = nullptr;  // voxels that may not leave (nullptr: none)
  int maxPasses = 12;
};

struct WellComposedStats {
  int64_t added = 0;
  int64_t removed = 0;
  int64_t remaining = 0;  // critical configurations left (0 when well-composed)
  int passes = 0;
};

// Number of critical configurations of `mask` (2x2 checkerboards in the three
// orientations plus 2x2x2 antipodal pairs); voxels outside the grid are 0.
int64_t countCriticalConfigurations(const MaskVolume& mask);

// Fails when a constraint volume does not match the mask's grid.
Result<WellComposedStats> makeWellComposed(MaskVolume& mask, const WellComposedOptions& options = {});

}  // namespace bf
