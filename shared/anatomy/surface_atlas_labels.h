// The atlas label of the cortex a surface vertex lies on: the label of the
// nearest labelled voxel of an atlas volume (AAL is drawn on the grey matter of
// Colin27 at 1 mm, so a white or pial vertex is within a voxel or two of its
// gyrus's label, and a label must never be interpolated).  The anatomy stage
// uses these labels only as seeds and priors: gyral borders are then moved onto
// the sulcal fundi of the surface itself (gyral_watershed.h).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "volume/volume.h"

namespace bf {

// For each point (world mm), the label of the nearest voxel (centre, world mm after adding `worldShift` to the
// point) whose label l has accepted[l] != 0 (accepted is indexed by label value; empty = every nonzero label),
// if it lies within maxDistanceMm; 0 otherwise.  Ties go to the voxel met first in a fixed offset order, so the
// result is deterministic.  O(#points · (r / voxel)^3) in the worst case, far less where labels are near.
std::vector<int> nearestAtlasLabels(const std::vector<Eigen::Vector3d>& points, const LabelVolume& atlas,
                                    const Eigen::Vector3d& worldShift, const std::vector<uint8_t>& accepted,
                                    double maxDistanceMm);

// The label of the voxel holding each point (nearest voxel centre), 0 outside the atlas.
std::vector<int> atlasLabelsAt(const std::vector<Eigen::Vector3d>& points, const LabelVolume& atlas,
                               const Eigen::Vector3d& worldShift);

}  // namespace bf
