// The feature stage in one call (thesis Chapter III): principal curvatures and
// directions, shape metrics, angle deficit, extremality, topological regions
// and extremal points of a triangle mesh.  Used by `brainforest curvature`;
// the WASM binding passes flat arrays (triangleMeshFromArrays) and reads the
// flat arrays of SurfaceFeatures back.
#pragma once

#include <vector>

#include "core/result.h"
#include "features/extremal_points.h"
#include "features/extremality.h"
#include "features/principal_curvatures.h"
#include "features/shape_metrics.h"
#include "features/topological_regions.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct SurfaceFeatureOptions {
  CurvatureOptions curvature;  // neighbourhood (rings / radius), normal weighting and refinement
  RegionOptions regions;       // flatness threshold
};

struct SurfaceFeatures {
  PrincipalCurvatures curvatures;
  ShapeMetrics metrics;
  std::vector<double> angleDeficit;  // #V, radians
  Extremality extremality;
  TopologicalRegions regions;
  ExtremalPoints extremalPoints;
};

// Validates the mesh (validateTriangleMesh) and the options; the message names
// the offending vertex, triangle or option.
Result<SurfaceFeatures> surfaceFeatures(const TriangleMesh& mesh, const SurfaceFeatureOptions& options = {},
                                        Progress progress = {});

}  // namespace bf
