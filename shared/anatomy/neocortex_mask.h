// Which vertices lie on neocortex: the atlas says so voxel by voxel, at the
// middle of each vertex's column (where the grey matter the atlas was drawn on
// is), and the answer is smoothed over the surface before it is thresholded.
// A single voxel lookup puts the edge of an unlabelled region (the medial
// wall) anywhere within its voxel and leaves speckle where the atlas has
// gaps (AAL covers ~96 % of the cortical ribbon directly); averaging the 0/1
// field over a couple of millimetres of surface and taking the 0.5 level puts
// the edge where the voxels' staircase is on average, and fills the gaps.
#pragma once

#include <cstdint>
#include <vector>

#include "surfaces/mesh_adjacency.h"

namespace bf {

// inside: per vertex 1 where the atlas voxel is neocortex, 0 where not.  iterations umbrella-averaging passes
// (λ = 0.5; about 0.5 edge² of variance each).  Returns 1 where the averaged field is >= 0.5.
std::vector<uint8_t> smoothedMask(const MeshAdjacency& adjacency, const std::vector<uint8_t>& inside, int iterations);

}  // namespace bf
