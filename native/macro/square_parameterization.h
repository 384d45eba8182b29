// One macro element mapped one-to-one onto the unit square (thesis V-C, the
// mapped templates; VI-B/C): the first part of issue 15's macro-element stage.
//
// A macro element is a topological disk on a triangulated cortical surface
// with 4 corners on its border.  Its border goes onto the square's sides,
// corner i at square corner i ((0,0), (1,0), (1,1), (0,1)), and every interior
// vertex is placed at the mean value coordinates (Floater 2003, "Mean value
// coordinates", CAGD 20) of its neighbours: one sparse linear system per
// coordinate, solved by CGAL's Mean_value_coordinates_parameterizer_3.  By
// Floater's theorem (Floater 2003, "One-to-one piecewise linear mappings over
// triangulations", Math. Comp. 72) the result is one-to-one when every weight
// is positive, the border goes homeomorphically onto a convex polygon and no
// interior edge joins two border vertices of one straight side.  Mean value
// weights are positive on any non-degenerate triangle; all three conditions are
// checked before the solve and the map itself after it.
//
// Conventions.
//  - Corners are given in the order in which the border loop meets them when it
//    is walked along the triangles' own orientation (counter-clockwise seen from
//    the side the triangles face, i.e. from outside a brain surface).  Then the
//    map preserves orientation: every (u,v) triangle, taken in its 3D vertex
//    order, turns counter-clockwise, and the patch's u x v points along the
//    surface normal, which the pairing of pial and white macro elements into
//    hexahedra relies on.  Corners listed the other way round are an error
//    (the message says how to reorder them), not a mirrored map.
//  - Side i runs from corner i to corner (i + 1) mod 4 in that loop order.  A
//    point of side i at parameter t in [0, 1] goes to
//    side 0: (t, 0), side 1: (1, t), side 2: (1 - t, 1), side 3: (0, 1 - t).
//    A neighbouring macro element walks a shared side the other way, so it
//    gives the reversed list of 1 - t to agree along it (to the rounding of
//    1 - (1 - t): at most half an ulp of 1).
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "core/result.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

// Optional border spacing per side.  parameters[i] empty: arc length along
// side i (3D edge lengths) divided by the side's length.  Otherwise one value
// per vertex of side i in loop order, both corners included (the side's edge
// count + 1 values): the first exactly 0, the last exactly 1, strictly
// increasing.  The values are used as given, so two macro elements given the
// same numbers put a shared side's vertices at the same places.
struct SquareSideParameters {
  std::array<std::vector<double>, 4> parameters;
};

struct SquareParameterization {
  std::vector<Eigen::Vector2d> uv;  // per vertex of the mesh (#V), in [0, 1]^2
  // The border loop in the triangles' orientation, starting at corner 0; corner i
  // is border[cornerIndex[i]] (cornerIndex[0] == 0).
  std::vector<int> border;
  std::array<int, 4> cornerIndex{};
  // Floater's condition: the smallest mean value coordinate lambda_ij = w_ij / sum_k w_ik
  // over the interior vertices (> 0 is checked; 1 when there is no interior vertex).
  double minMeanValueCoordinate = 1;
  // The map's check: the smallest (u,v) triangle area divided by the mean (1 / #T; > 0 is checked),
  // and the interior vertices the solve put outside [0, 1]^2 by rounding (at most 1e-12), moved onto it.
  double minAreaRatio = 0;
  int clampedVertices = 0;
};

// `mesh`: a valid triangle mesh (triangle_mesh.h) that is a topological disk:
// every vertex in a triangle, connected, edge- and vertex-manifold, consistently
// oriented, one border loop, Euler characteristic 1.  `corners`: 4 distinct
// border vertex ids in loop order (see above).  Fails, with the reason, when
// the mesh is not such a disk (its components, border loops and Euler
// characteristic), a corner is out of range, not on the border, repeated or out
// of order, a side's given parameters do not fit, a side has zero length, an
// interior edge joins two vertices of one side, a mean value weight is not
// positive and finite (a degenerate 3D triangle), the solver fails, or the
// check of the map fails (a flipped or degenerate (u,v) triangle, a vertex
// outside the square).  A 50 K-vertex disk takes about 0.7 s, 0.5 s of it
// Eigen's SparseLU factorization (TimesA50KVertexDisk).
Result<SquareParameterization> parameterizeOnSquare(const TriangleMesh& mesh, const std::array<int, 4>& corners,
                                                    const SquareSideParameters& sides = {});

}  // namespace bf
