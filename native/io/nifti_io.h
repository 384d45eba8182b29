// NIfTI-1 volumes (.nii, .nii.gz) through niftiio: any datatype and axis
// orientation; world coordinates from the sform, the qform as fallback, the
// voxel sizes alone when neither is set.
#pragma once

#include <string>

#include "core/result.h"
#include "volume/volume.h"

namespace bf::io {

Result<ScalarVolume> readScalarVolume(const std::string& path);  // intensities, scaled by scl_slope/inter
Result<MaskVolume> readMaskVolume(const std::string& path);      // nonzero voxels -> 1
Result<LabelVolume> readLabelVolume(const std::string& path);    // integer labels

// Writers (write to a temporary file, then rename).  Compression follows the
// extension (.nii.gz compressed).
Status writeMaskVolume(const std::string& path, const MaskVolume& volume);
Status writeLabelVolume(const std::string& path, const LabelVolume& volume);
Status writeScalarVolume(const std::string& path, const ScalarVolume& volume);

}  // namespace bf::io
