// Nearest-neighbour resampling of a label volume onto another grid, in world
// millimetres (labels must never be interpolated).
#pragma once

#include "volume/volume.h"

namespace bf {

// For each voxel of `grid`, the label of `labels` at the same world point
// (plus `worldShift`, in mm, which corrects a known offset between the two
// headers), 0 outside `labels`.
LabelVolume resampleLabelsNearest(const LabelVolume& labels, const Eigen::Matrix4d& gridToWorld,
                                  const std::array<int, 3>& gridDims, const Eigen::Vector3d& worldShift);

}  // namespace bf
