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
// The reader takes every data array that is neither a POINTSET, a TRIANGLE
// nor a LABEL array, each #V (or #V x 1), float32, float64 or int32, named by
// its "Name" metadata entry ("" if none), values as stored (NaN kept).
//
// Labels (.label.gii): one int32 data array (NIFTI_INTENT_LABEL, #V) whose
// "Name" is the file name without ".label.gii", and the file's LabelTable
// (key, name, RGBA in [0, 1]), as Workbench and nibabel read them.  Every
// value must be a key of the table, both ways: the writer refuses to write
// such a file, the reader to read one.  A table without colours reads with
// the labelColour() of each key.
#pragma once

#include <string>
#include <vector>

#include "anatomy/gyral_anatomy.h"

#include "core/result.h"
#include "io/vertex_data.h"
#include "surfaces/triangle_mesh.h"

namespace bf::io {

Result<TriangleMesh> readGiftiSurface(const std::string& path);

// Atomic (temporary file, then rename).
Status writeGiftiMetrics(const std::string& path, const std::vector<NamedVertexArray>& arrays);

// The named arrays of a metric file, in file order (#arrays >= 1, all #V).
Result<std::vector<NamedVertexArray>> readGiftiMetrics(const std::string& path);

struct GiftiLabel {
  int key = 0;
  std::string name;
  float rgba[4] = {0, 0, 0, 1};  // each in [0, 1]
};

struct GiftiLabelFile {
  std::vector<int> keys;          // #V, each a key of `table`
  std::vector<GiftiLabel> table;  // in file order, keys distinct
};

// Atomic (temporary file, then rename).  Fails, writing nothing, when `keys`
// is empty, a key of `keys` is not in `table`, the table repeats a key, a
// colour component is outside [0, 1] or a name contains "]]>" (the end of the
// CDATA section GIFTI stores names in).  `anatomicalStructure` ("CortexLeft",
// "CortexRight"), if given, is the file's AnatomicalStructurePrimary, which
// Workbench uses to put the file on the matching surface.
Status writeGiftiLabels(const std::string& path, const std::vector<int>& keys, const std::vector<GiftiLabel>& table,
                        const std::string& anatomicalStructure = "");

Result<GiftiLabelFile> readGiftiLabels(const std::string& path);

// Stable, distinct colours: key 0 is grey (0.6, 0.6, 0.6); key k > 0 has the
// hue k x 137.508 degrees (the golden angle: consecutive keys, often
// neighbours on the surface, differ most), saturation 0.7, and the value
// 0.95, 0.75, 0.85, 0.65 by k mod 4, so that keys whose hues nearly coincide
// (k and k + 13, 21, 34, 55) still differ in lightness: over keys 0..45 no two
// colours are closer than 0.1 in RGB.  Alpha 1.
GiftiLabel labelWithColour(int key, std::string name);

// The label table of the anatomy stage's *.gyri.label.gii: key 0
// "non-neocortex", then each gyrus's id with its atlas name.
std::vector<GiftiLabel> gyralLabelTable(const GyralAnatomy& anatomy);

}  // namespace bf::io
