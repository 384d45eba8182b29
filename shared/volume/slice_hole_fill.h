// Holes of a binary volume seen slice by slice: background regions of a 2D
// slice that are not 4-connected to the slice border.  Ventricles are holes
// of the white matter in every orientation, sulci open to the brain's
// surface in most, so voting over the three orthogonal orientations fills
// the former and leaves the latter (FreeSurfer's "filled" volume uses the
// same observation).
#pragma once

#include "volume/volume.h"

namespace bf {

// 1 where a voxel is background of `mask` and a hole in at least `minVotes`
// of the three axis-aligned slice orientations.
MaskVolume sliceHoles(const MaskVolume& mask, int minVotes);

}  // namespace bf
