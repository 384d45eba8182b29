// The feature stage pipeline (see surface_features.h); thesis Chapter III.
#include "features/surface_features.h"

#include "features/angle_deficit.h"
#include "surfaces/mesh_adjacency.h"

namespace bf {

Result<SurfaceFeatures> surfaceFeatures(const TriangleMesh& mesh, const SurfaceFeatureOptions& options,
                                        Progress progress) {
  if (Status s = validateTriangleMesh(mesh); !s) return Result<SurfaceFeatures>::failFrom(s);
  if (Status s = validateNeighbourhoodOptions(options.curvature.neighbourhood); !s)
    return Result<SurfaceFeatures>::failFrom(s);
  progress.report("adjacency", 0.0);
  const MeshAdjacency adjacency = buildMeshAdjacency(mesh);
  SurfaceFeatures f;
  auto pc = principalCurvatures(mesh, adjacency, options.curvature, progress);
  if (!pc) return Result<SurfaceFeatures>::failFrom(pc);
  f.curvatures = std::move(*pc);
  f.metrics = shapeMetrics(f.curvatures.k1, f.curvatures.k2);
  f.angleDeficit = angleDeficits(mesh, adjacency);
  progress.report("extremality", 0.0);
  auto ex = extremality(mesh, adjacency, f.curvatures, options.curvature.neighbourhood);
  if (!ex) return Result<SurfaceFeatures>::failFrom(ex);
  f.extremality = std::move(*ex);
  progress.report("regions", 0.0);
  auto regions = topologicalRegions(mesh, adjacency, f.curvatures.k1, f.curvatures.k2, options.regions);
  if (!regions) return Result<SurfaceFeatures>::failFrom(regions);
  f.regions = std::move(*regions);
  f.extremalPoints = extremalPoints(mesh, adjacency, f.curvatures, f.extremality, f.regions);
  progress.report("regions", 1.0);
  return f;
}

}  // namespace bf
