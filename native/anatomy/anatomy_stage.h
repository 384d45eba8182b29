// The anatomy stage (thesis V-B/C/D, VI-A/B, automated): both cortical
// surfaces of a hemisphere divided into lobes and gyri bounded by sulcal
// fundi, the medial wall left out, with each gyrus's line of symmetry and
// ribs and the columns joining the white surface to the pial one.  Shared by
// `brainforest anatomy` and `brainforest build`; writes the files of
// docs/formats.md "Gyral anatomy".  The steps:
//   inputs checked (closed surfaces, atlas overlap, table, side), smoothed
//   copies (surfaces/taubin_smoothing), sulcal depth below the convex hull
//   (convex_hull + anatomy/sulcal_depth), nearest atlas labels
//   (anatomy/surface_atlas_labels), nesting (surface_nesting), columns
//   (anatomy/cortical_columns), gyri on the white surface
//   (anatomy/gyral_labelling), carried to the pial surface along the columns,
//   lines of symmetry and ribs (anatomy/gyral_line_of_symmetry, gyral_ribs),
//   the hierarchy and the borders of both surfaces.
#pragma once

#include <string>

#include "anatomy/gyral_anatomy.h"
#include "anatomy/pial_offset.h"
#include "core/json.h"
#include "core/result.h"
#include "surfaces/triangle_mesh.h"
#include "volume/label_table.h"
#include "volume/volume.h"

namespace bf {

struct AnatomyInputs {
  TriangleMesh pial, white;
  LabelVolume atlas;
  LabelTable table;
  Eigen::Vector3d atlasShift = Eigen::Vector3d::Zero();
  bool rightHemisphere = true;
  // For messages and the report.
  std::string pialPath, whitePath, atlasPath, tablePath;
};

struct AnatomyOptions {
  int smoothingIterations = 20;  // Taubin λ|μ pairs for the copies depth and borders are measured on
  double labelRadiusMm = 3.0;    // the gyrus of a vertex: the nearest cortical atlas voxel this near its column's middle
  int maskSmoothingIterations = 10;  // of the neocortex mask over the surface (about 1.5 mm; neocortex_mask.h)
  double seedErosionMm = 3.0;
  // Of the neocortex's white area, at most this much may stay unnested after the repair (its defects).
  double maxNestingDefectFraction = 0.005;
  // The columns and the pial surface the later stages use: `laplace` (the default), streamlines to the
  // reconstructed pial surface (anatomy/cortical_columns.h), which fold under fused sulci; or `offset`, the white
  // pushed outward with the white's triangles (anatomy/pial_offset.h), which does not fold but is refused on
  // Colin27 today (columns that cannot be made to clear the surfaces; docs/formats.md).
  enum class Columns { offset, laplace } columns = Columns::laplace;
  PialOffsetOptions offset;
};

struct AnatomyResult {
  GyralAnatomy anatomy;
  // The surfaces the labels index: the inputs, with the vertices where the two crossed or touched pushed apart
  // (anatomy/nesting_repair.h: the white inwards, the pial outwards); same vertices, same triangles.
  // With Columns::offset the pial is the white pushed outward (white's triangles, vertex i the pial end of white
  // vertex i's column) and `inputPial` the repaired reconstruction it was measured against.
  TriangleMesh white, pial, inputPial;
  // White vertices of the neocortex the repair left on or outside the pial surface or on a triangle crossing it,
  // ascending (anatomy.json nesting.defects); the rest of the neocortex is strictly inside.
  std::vector<int> nestingDefects;
  Json report;  // steps, times, counts, checks (anatomy.json "report")
  Json nesting;  // anatomy.json "nesting": before and after the repair, over the neocortex
};

Result<AnatomyResult> computeAnatomy(const AnatomyInputs& inputs, const AnatomyOptions& options = {},
                                     const Progress& progress = {});

// DIR/{pial,white}.surf.gii, {pial,white}.gyri.label.gii, white.columns.func.gii, anatomy.json: each written to a
// temporary folder inside DIR first and renamed into DIR when all are written, so a failure leaves none of them.
Status writeAnatomy(const std::string& dir, const AnatomyInputs& inputs, const AnatomyResult& result);

}  // namespace bf
