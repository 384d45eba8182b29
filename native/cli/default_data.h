// The default input: Colin27 and the AAL atlas from Debian's mricron-data
// package, and the measured header correction between them.
#pragma once

#include <Eigen/Dense>

namespace bf::cli {

inline constexpr const char* kDefaultT1 = "/usr/share/mricron/templates/ch2better.nii.gz";
inline constexpr const char* kDefaultAtlas = "/usr/share/mricron/templates/aal.nii.gz";
inline constexpr const char* kDefaultAtlasTable = "/usr/share/mricron/templates/aal.nii.txt";

// ch2better's header places it about half a 0.5 mm voxel off the 1 mm ch2
// grid the AAL atlas was drawn on: ch2 resampled onto ch2better correlates
// best when ch2better's world points are shifted by this much (measured by
// tools/measure_header_offset.py; docs/formats.md "Default data").  Applied
// only when the default T1 is used with the default atlas.
inline Eigen::Vector3d defaultAtlasShift() { return Eigen::Vector3d(0.5, -0.5, 0.0); }

}  // namespace bf::cli
