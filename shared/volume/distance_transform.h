// Exact Euclidean distance transform of a binary volume on an anisotropic
// grid: Felzenszwalb & Huttenlocher (2012), "Distance Transforms of Sampled
// Functions" — separable lower envelopes of parabolas, linear time.
#pragma once

#include "volume/volume.h"

namespace bf {

// Squared distance in mm² from each voxel centre to the nearest voxel centre
// where `mask` equals `target` (0 at those voxels).  Voxel edge lengths come
// from the columns of voxelToWorld (the affine's shear is ignored).  If no
// voxel equals `target`, every distance is +infinity.
Volume<float> squaredDistanceTo(const MaskVolume& mask, uint8_t target);

}  // namespace bf
