// Ventricles as the enclosed fluid whose nearest tissue is white matter.
// Fluid the brain encloses slice by slice (slice_hole_fill.h) is either
// ventricular — lined by white matter and deep grey nuclei (ependyma) — or
// sulcal/cisternal — lined by cortical grey.  The pockets connect to each
// other in places, so the decision is made per voxel: a fluid voxel is
// ventricular when the nearest tissue, along paths through the fluid, is
// white (a geodesic Voronoi partition of the fluid by its lining).  The
// ependymal wall itself is a partial-volume rim of fluid and white matter that
// reads as grey, so tissue within `rimMm` of white counts as white lining;
// cortex lining a sulcus is thicker than that.
#pragma once

#include "volume/volume.h"

namespace bf {

// `pockets`: candidate fluid voxels; `white`: white matter + deep grey of the
// hemisphere; `tissue`: all brain tissue.  Returns the pocket voxels whose
// nearest tissue is white.
MaskVolume ventriclesNearestToWhite(const MaskVolume& pockets, const MaskVolume& white, const MaskVolume& tissue,
                                    double rimMm = 1.0);

}  // namespace bf
