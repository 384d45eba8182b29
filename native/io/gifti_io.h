// GIFTI through libgiftiio (Debian libgiftiio-dev): reading .surf.gii
// surfaces, writing .func.gii metric files that Connectome Workbench opens.
//
// Surfaces: the data arrays with intent NIFTI_INTENT_POINTSET (float32 or
// float64, #V x 3) and NIFTI_INTENT_TRIANGLE (int32, #T x 3), row- or
// column-major.  Coordinates are taken as stored (the data space; a
// CoordinateSystemTransformMatrix, if any, is not applied).
//
// Metrics: one file with one float32 data array (NIFTI_INTENT_NONE, #V) per
// named array, each with a "Name" metadata entry, so Workbench shows the
// arrays as the named maps of one metric file (wb_command -file-information
// lists them; -metric-stats ... -column NAME selects one), gzip-base64 encoded.
#pragma once

#include <string>
#include <vector>

#include "core/result.h"
#include "io/vertex_data.h"
#include "surfaces/triangle_mesh.h"

namespace bf::io {

Result<TriangleMesh> readGiftiSurface(const std::string& path);

// Atomic (temporary file, then rename).
Status writeGiftiMetrics(const std::string& path, const std::vector<NamedVertexArray>& arrays);

}  // namespace bf::io
