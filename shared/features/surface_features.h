// The feature stage in one call (thesis Chapter III): principal curvatures and
// directions, shape metrics, angle deficit, extremality, topological regions
// and extremal points of a triangle mesh.  Used by `brainforest curvature`;
// the WASM binding passes flat arrays (triangleMeshFromArrays) and reads the
// flat arrays of SurfaceFeatures back.
//
// Scale (SurfaceFeatureOptions::smoothing): a surface reconstructed section by
// section carries terraces one section apart (0.7 mm for the build), and a
// 2-ring fit measures their curvature (radii of half a millimetre) instead of
// the folds'.  With smoothing.iterations > 0 the features are those of a
// Taubin-smoothed copy (Taubin 1995; surfaces/taubin_smoothing.h), a low-pass
// filter that takes out the terraces and keeps the millimetre-scale fundi and
// crowns; the copy has the input's connectivity, so every per-vertex array
// still indexes the input's vertices.  Two outputs are put back on the input:
// the region areas (topologicalRegions of the input's triangles) and the
// extremal points' positions (the input vertex plus the same sub-vertex
// offset).  Measured on Colin27 and on analytic shapes: docs/formats.md
// "Curvature outputs".
#pragma once

#include <vector>

#include "core/result.h"
#include "features/extremal_points.h"
#include "features/extremality.h"
#include "features/principal_curvatures.h"
#include "features/shape_metrics.h"
#include "features/topological_regions.h"
#include "surfaces/taubin_smoothing.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

// The scale `brainforest build` and (by default) `brainforest curvature` measure
// at: Taubin λ|μ pairs (TaubinOptions' λ = 0.5, μ = -0.53), then the
// interpolating order-2 fit over the vertices within kFeatureRadiusMm.  Why both:
// uniform-weight Taubin smoothing of an irregular mesh leaves micrometre bumps
// that a 2-ring fit turns into curvature noise (10K sphere, H p95 0.26 % raw ->
// 20 % after 20 pairs), which a 2 mm disc averages out (5.6 % after 100 pairs);
// the disc alone keeps half of the terraces' error that the smoothing takes out
// (terraced sphere, H p95: 2 rings 79 %, 2 mm 8.4 %, both 5.8 %).  100 pairs, not
// 20: on Colin27's white surface 20 leave a striping at the section frequency
// (|correlation| with the section phase 0.065; 100: 0.008, the peer's 0.003), and
// the agreement with an independent marching-cubes peer grows a little
// (docs/formats.md "Curvature outputs").
constexpr int kFeatureSmoothingIterations = 100;
constexpr double kFeatureRadiusMm = 2.0;

struct SurfaceFeatureOptions {
  CurvatureOptions curvature;  // neighbourhood (rings / radius), normal weighting and refinement
  RegionOptions regions;       // flatness threshold
  // Taubin smoothing of a copy before the fit; iterations 0 (this struct's
  // default, the raw mesh) or 1..kMaxFeatureSmoothingIterations, λ > 0, μ < -λ.
  TaubinOptions smoothing = {0, 0.5, -0.53};
};

constexpr int kMaxFeatureSmoothingIterations = 1000;

// SurfaceFeatureOptions at the millimetre scale above (the build's), with the
// automatic fit (CurvatureFit::kAuto).
SurfaceFeatureOptions millimetreScaleFeatureOptions();

struct SurfaceFeatures {
  PrincipalCurvatures curvatures;
  ShapeMetrics metrics;
  std::vector<double> angleDeficit;  // #V, radians
  Extremality extremality;
  TopologicalRegions regions;
  ExtremalPoints extremalPoints;
  TaubinOptions smoothing;    // what was applied (iterations 0: none)
  double smoothingShiftMm = 0;  // RMS distance of the smoothed copy's vertices from the input's (mm)
};

// Validates the mesh (validateTriangleMesh) and the options; the message names
// the offending vertex, triangle or option.  With smoothing, the curvatures,
// metrics, angle deficits and extremality are those of the smoothed copy at
// each vertex (see the top of this file).
Result<SurfaceFeatures> surfaceFeatures(const TriangleMesh& mesh, const SurfaceFeatureOptions& options = {},
                                        Progress progress = {});

}  // namespace bf
