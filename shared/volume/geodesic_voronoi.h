// Geodesic Voronoi partition of a domain from labelled seeds: each domain
// voxel takes the label of the nearest seed along paths inside the domain
// (6-connected breadth-first search, i.e. city-block geodesic distance).
// Used to give unlabelled tissue (white matter, brainstem) the side and lobe
// of the nearest atlas label without crossing CSF gaps, the way the
// cerebrum and the cerebellum are separated by the tentorium.
#pragma once

#include <cstdint>

#include "volume/volume.h"

namespace bf {

struct VoronoiPartition {
  LabelVolume label;       // seed label reaching each voxel (0 = unreached / outside the domain)
  Volume<uint16_t> steps;  // geodesic distance in voxel steps (65535 = unreached)
};

// `seeds`: nonzero = seed label; `domain`: 1 = voxels the search may cross.
VoronoiPartition geodesicVoronoi(const LabelVolume& seeds, const MaskVolume& domain);

}  // namespace bf
