// Cortical columns: for each white-surface vertex, its partner point on the
// pial surface, joined by a path through the cortical shell that crosses
// neither surface and no other column; and, traced inward, the same for each
// pial vertex.  They give both surfaces one decomposition and the macro-
// element stage its w direction (thesis V-D).
//
// Method: Laplace streamlines (Jones, Buchbinder and Aharon 2000, "Three-
// dimensional mapping of cortical thickness using Laplace's equation").  Both
// closed surfaces are rasterized on a grid; Laplace's equation is solved on
// the shell voxels (u = 0 inside the white, u = 1 outside the pial) by
// conjugate gradients, and each column follows the normalized gradient of u
// (central differences interpolated trilinearly, RK2 midpoint steps) from its vertex until its segment crosses
// the other surface (TriangleBvh::firstHit).  Streamlines of a gradient field
// never cross each other, so neighbouring columns do not.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "core/result.h"
#include "surfaces/triangle_bvh.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct ColumnOptions {
  double voxelMm = 0.5;        // grid spacing of the Laplace solve
  double stepMm = 0.1;         // streamline step
  // Shell voxels nearer the pial than this many voxels are set u = 1, to part the banks of closed sulci.  Off:
  // on Colin27 0.5 gave more folds (7.6 % -> 9.2 % of traced triangles), not fewer.
  double pialSheetVoxels = 0;
  double farStepMm = 0.4;      // streamline step where no triangle of either surface is within a chord
  double checkEveryMm = 0.4;   // path length between tests for crossing a surface
  double tolerance = 1e-5;     // conjugate gradients stop at |r| <= tolerance |b|
  int maxIterations = 1000;    // of conjugate gradients
  double maxLengthMm = 12;     // a column not ending on the other surface within this is a fallback
  int threads = 2;             // streamlines are traced in this many pieces at once (core/parallel.h)
};

struct CorticalColumns {
  std::vector<Eigen::Vector3d> whiteToPial;  // per white vertex: where its column ends on the pial surface
  std::vector<int> whiteToPialTriangle;       // the pial triangle holding that end
  std::vector<Eigen::Vector3d> pialToWhite;   // per pial vertex: where its column (traced inward) ends on the white
  std::vector<int> pialToWhiteTriangle;       // the white triangle holding that end
  std::vector<double> whiteLengthMm;          // column length (path length) per white vertex
  std::vector<double> pialLengthMm;           // the same per pial vertex
  // Columns not traced by the field: the streamline left the shell through the surface it started on, did not
  // reach the other surface within maxLengthMm, left the grid, or found no gradient (the surfaces touch or are
  // not nested there).  Their end is the closest point of the other surface instead, length its distance.
  int whiteFallbacks = 0, pialFallbacks = 0;
  int fallbacks = 0;  // whiteFallbacks + pialFallbacks
  std::vector<unsigned char> whiteFellBack, pialFellBack;  // 1 where the column is a fallback
  // Fallbacks by cause (both surfaces): crossed the surface it started on, longer than maxLengthMm, left the
  // grid, lost the gradient after the first step, ended off the other surface.
  int fallbackCrossedStart = 0, fallbackTooLong = 0, fallbackLeftGrid = 0, fallbackNoGradient = 0;
  int fallbackEndOffSurface = 0;  // traced to an end that is not on the other surface (a tracing fault, caught)

  // Solver stats.
  std::array<int, 3> gridDims{0, 0, 0};
  Eigen::Vector3d gridOrigin = Eigen::Vector3d::Zero();  // centre of voxel (0, 0, 0), world mm
  long shellVoxels = 0;                                  // unknowns of the Laplace solve
  int iterations = 0;
  double relativeResidual = 0;
  double rasterizeSeconds = 0, solveSeconds = 0, traceSeconds = 0;
};

// Both surfaces closed and outward oriented (TriangleMesh's convention), the white inside the pial where the
// columns are wanted.  Fails (naming the surface) on an invalid mesh, or when the grid would exceed 2^31 voxels.
// `trees` (optional): TriangleBvh's of the two surfaces as they are, when the caller has them (a million-triangle
// tree takes a second and a half to build; the check below can use the same ones).
struct SurfaceTrees {
  const TriangleBvh* white = nullptr;
  const TriangleBvh* pial = nullptr;
};
Result<CorticalColumns> corticalColumns(const TriangleMesh& white, const TriangleMesh& pial,
                                        const ColumnOptions& options = {}, const Progress& progress = {},
                                        SurfaceTrees trees = {});

// An independent check of columns, from the surfaces and the ends alone.
struct ColumnCheck {
  // Distance of each end to the surface it should lie on.
  double maxEndDistanceMm = 0, p95EndDistanceMm = 0;
  // Column chords (vertex -> end) crossing a surface other than at their two ends: white columns crossing the
  // white (after leaving it) or the pial (before their end); likewise for pial columns.
  int crossingWhite = 0, crossingPial = 0;
  // Triangles of the white surface whose image under whiteToPial turns over relative to the pial normals at the
  // ends (or has no area): there the map folds, i.e. neighbouring columns cross.  Likewise pial -> white.
  int foldedTriangles = 0, foldedPialTriangles = 0;
  double lengthP50Mm = 0, lengthP95Mm = 0;  // of white columns
};

ColumnCheck checkColumns(const TriangleMesh& white, const TriangleMesh& pial, const CorticalColumns& columns,
                         SurfaceTrees trees = {});

}  // namespace bf
