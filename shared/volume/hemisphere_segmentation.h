// Segmentation of one cerebral hemisphere of a brain-extracted T1 MRI into a
// white solid (white matter with deep grey nuclei and ventricles filled) and
// a pial solid (white solid + cortical grey), both topological balls — the
// automatic replacement for the thesis's hand tracing (Chapter VIII-A and
// future work item 1).
//
// Pipeline: atlas labels resampled onto the T1 grid (nearest neighbour, world
// mm) -> geodesic Voronoi of the atlas over the brain gives every voxel a side
// and a lobe and separates cerebrum from cerebellum/brainstem -> a Gaussian
// mixture of the hemisphere's intensities gives the grey/white and
// grey/background thresholds -> topology-preserving growth from a deep white
// seed (white solid) and then from the white solid (pial solid).
#pragma once

#include "core/json.h"
#include "core/result.h"
#include "volume/label_table.h"
#include "volume/volume.h"

namespace bf {

enum class Hemisphere { Left = 1, Right = 2 };

struct SegmentationOptions {
  Hemisphere hemisphere = Hemisphere::Right;
  // Added to world coordinates when looking up the atlas (mm): corrects a
  // known header offset between the T1 and the atlas grid.
  Eigen::Vector3d atlasShift = Eigen::Vector3d::Zero();
};

struct HemisphereSegmentation {
  MaskVolume white;   // cropped to the hemisphere (its affine places it in world space)
  MaskVolume pial;
  MaskVolume ribbon;  // pial and not white: the cortical ribbon
  Json report;        // thresholds, counts, volumes, topology, per-lobe ribbon volume, thickness, coverage
};

// `t1`: brain-extracted T1 (zero outside the brain); `atlas` + `table`: AAL-
// style labels with 4-digit codes (see label_table.h).
Result<HemisphereSegmentation> segmentHemisphere(const ScalarVolume& t1, const LabelVolume& atlas,
                                                 const LabelTable& table, const SegmentationOptions& options,
                                                 const Progress& progress = {});

}  // namespace bf
