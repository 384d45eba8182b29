// The feature stage pipeline (see surface_features.h); thesis Chapter III.
#include "features/surface_features.h"

#include <cmath>
#include <string>

#include "features/angle_deficit.h"
#include "surfaces/mesh_adjacency.h"

namespace bf {
namespace {

Status validateSmoothing(const TaubinOptions& s) {
  if (s.iterations < 0 || s.iterations > kMaxFeatureSmoothingIterations)
    return Status::fail("smoothing iterations must be 0.." + std::to_string(kMaxFeatureSmoothingIterations) +
                        " (got " + std::to_string(s.iterations) + ")");
  if (s.iterations > 0 && !(std::isfinite(s.lambda) && std::isfinite(s.mu) && s.lambda > 0 && s.mu < -s.lambda))
    return Status::fail("smoothing needs lambda > 0 and mu < -lambda (got lambda " + std::to_string(s.lambda) +
                        ", mu " + std::to_string(s.mu) + ")");
  return Status::ok();
}

}  // namespace

SurfaceFeatureOptions millimetreScaleFeatureOptions() {
  SurfaceFeatureOptions o;
  o.smoothing.iterations = kFeatureSmoothingIterations;
  o.curvature.neighbourhood.radius = kFeatureRadiusMm;
  // The more accurate of order 4 interpolating and order 2 approximating for
  // the mesh (principal_curvatures.h): on clean meshes 100x more accurate
  // than order 2 interpolating, on marching-cubes ones mostly 1.5-2x
  // (tools/bench/curvature_accuracy fits).
  o.curvature.fit = CurvatureFit::kAuto;
  return o;
}

Result<SurfaceFeatures> surfaceFeatures(const TriangleMesh& mesh, const SurfaceFeatureOptions& options,
                                        Progress progress) {
  if (Status s = validateTriangleMesh(mesh); !s) return Result<SurfaceFeatures>::failFrom(s);
  if (Status s = validateNeighbourhoodOptions(options.curvature.neighbourhood); !s)
    return Result<SurfaceFeatures>::failFrom(s);
  if (Status s = validateSmoothing(options.smoothing); !s) return Result<SurfaceFeatures>::failFrom(s);
  progress.report("adjacency", 0.0);
  const MeshAdjacency adjacency = buildMeshAdjacency(mesh);
  SurfaceFeatures f;
  f.smoothing = options.smoothing;
  // The fit's geometry: the input, or its smoothed copy (same triangles, same adjacency).
  TriangleMesh smoothed;
  if (options.smoothing.iterations > 0) {
    progress.report("smoothing", 0.0);
    smoothed.triangles = mesh.triangles;
    smoothed.vertices = taubinSmoothing(mesh, adjacency, options.smoothing);
    double sum = 0;
    for (size_t v = 0; v < mesh.vertices.size(); ++v) sum += (smoothed.vertices[v] - mesh.vertices[v]).squaredNorm();
    f.smoothingShiftMm = mesh.vertices.empty() ? 0.0 : std::sqrt(sum / mesh.vertices.size());
  }
  const TriangleMesh& geometry = options.smoothing.iterations > 0 ? smoothed : mesh;
  auto pc = principalCurvatures(geometry, adjacency, options.curvature, progress);
  if (!pc) return Result<SurfaceFeatures>::failFrom(pc);
  f.curvatures = std::move(*pc);
  f.metrics = shapeMetrics(f.curvatures.k1, f.curvatures.k2);
  f.angleDeficit = angleDeficits(geometry, adjacency);
  progress.report("extremality", 0.0);
  auto ex = extremality(geometry, adjacency, f.curvatures, options.curvature.neighbourhood);
  if (!ex) return Result<SurfaceFeatures>::failFrom(ex);
  f.extremality = std::move(*ex);
  progress.report("regions", 0.0);
  auto regions = topologicalRegions(mesh, adjacency, f.curvatures.k1, f.curvatures.k2, options.regions);
  if (!regions) return Result<SurfaceFeatures>::failFrom(regions);
  f.regions = std::move(*regions);
  // Regions are vertex sets, the same on both; their areas are the input's triangles'.
  f.extremalPoints = extremalPoints(geometry, adjacency, f.curvatures, f.extremality, f.regions);
  if (&geometry != &mesh)
    for (size_t i = 0; i < f.extremalPoints.vertex.size(); ++i) {
      const int v = f.extremalPoints.vertex[i];
      for (int k = 0; k < 3; ++k) f.extremalPoints.position[3 * i + k] += mesh.vertices[v][k] - geometry.vertices[v][k];
    }
  progress.report("regions", 1.0);
  return f;
}

}  // namespace bf
