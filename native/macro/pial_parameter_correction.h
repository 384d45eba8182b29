// Pial parameter correction: the pial patches refitted to the pial surface's
// own points.  The first pial data are the ends of the white grid's columns,
// and Laplace streamlines fan out under the pial crowns and skip the pial's
// own small folds (the field's gradient is weakest where the pial is convex),
// so the first patches cut across what no column reaches (Colin27: 17 % of
// the pial vertices 0.3 mm or more away).  Each round inverts every pial
// vertex of an element on its current patch (the closest point: Hoschek's
// parameter correction, "Intrinsic parametrization for approximation", CAGD
// 1988), lays the element's pial triangles out at those parameters and
// samples the pial surface at the fitting grid's nodes through them; a node
// outside the laid-out triangles keeps its datum.  The data stay points of the
// pial surface itself (never of a patch), and the caller refits them on the
// same knots, so shared sides keep one knot vector.
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "core/result.h"
#include "splines/bspline_surface.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct PialGrid {
  std::vector<double> u, v;    // the fitting grid's parameters
  std::vector<double> values;  // its data, u-major, 3 per node (updated in place)
};

struct PialCorrectionStats {
  int rounds = 0;
  long resampledNodes = 0, nodes = 0;  // of the last round: nodes given a pial-surface point, of all
  long insideVertices = 0;  // of the last round: vertices laid out inside their patch (not on its border)
};

// `element[p]`: the 0-based element of pial vertex p, or -1 outside the neocortex; `parameters[p]` its (u, v)
// on that element's patch: where the first round lays the triangles out when `layOutFirst` (the feet of the
// pial vertices' own columns), else the start of the first inversion; on return, each vertex's last closest
// point. `refit(k, grid)` fits element k's grid again (the caller's knots and smoothing).
[[nodiscard]] Result<PialCorrectionStats> correctPialParameters(
    const TriangleMesh& pial, const std::vector<int>& element, std::vector<Eigen::Vector2d>& parameters,
    bool layOutFirst, std::vector<BSplineSurface>& patches, std::vector<PialGrid>& grids, int rounds,
    const std::function<Result<BSplineSurface>(int, const PialGrid&)>& refit);

}  // namespace bf
