// Digital topology of binary volumes with the (26, 6) adjacency pair:
// 26-connectivity for the object, 6-connectivity for the background, the
// pair under which the union of closed unit cubes is the object's topology.
//
// - isSimplePoint: Bertrand & Malandain (1994), "A new characterization of
//   three-dimensional simple points": x is simple for X iff X ∩ N26*(x) has
//   one 26-component and X̄ ∩ N18(x) has one 6-component 6-adjacent to x.
//   Adding or removing a simple point changes no topology (components,
//   tunnels, cavities).
// - topologyOf: components (26), cavities (6-connected background components
//   not reaching the border), Euler characteristic of the cubical complex,
//   and from them the first Betti number (tunnels = total genus of the
//   boundary surfaces): b1 = b0 + b2 - chi.
#pragma once

#include <cstdint>

#include "volume/volume.h"

namespace bf {

// Neighbourhood of a voxel as a 27-bit mask: bit (dz+1)*9 + (dy+1)*3 + (dx+1)
// is set when that neighbour is in the object (bit 13 = the voxel itself).
using Neighbourhood = uint32_t;

// True if the centre voxel is simple for the object described by `n`
// (the centre bit is ignored: the test is the same for adding and removing).
bool isSimplePoint(Neighbourhood n);

// The 3x3x3 neighbourhood of (i, j, k) in `mask` (voxels outside the grid are background).
Neighbourhood neighbourhoodOf(const MaskVolume& mask, int i, int j, int k);

struct VolumeTopology {
  int components = 0;   // 26-connected components of the object
  int cavities = 0;     // 6-connected background components enclosed by the object
  int64_t euler = 0;    // Euler characteristic of the union of closed voxel cubes
  int64_t tunnels = 0;  // first Betti number b1 = components + cavities - euler (total genus)
  int64_t voxels = 0;
  bool isBall() const { return components == 1 && cavities == 0 && tunnels == 0; }
};

VolumeTopology topologyOf(const MaskVolume& mask);

// Label 26-connected components (1..n, 0 = background); returns n.
int labelComponents26(const MaskVolume& mask, Volume<int32_t>& labels);

}  // namespace bf
