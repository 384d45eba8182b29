// The zero set of a piecewise-linear per-vertex field on a triangle mesh, as
// polylines of points on the mesh's edges (marching triangles).  A vertex
// where the field is exactly 0 counts as positive, so each triangle the set
// passes through holds exactly one segment, between two of its edges; the segments join into chains through
// the edges they share.  The gyral lines are such zero sets (of d_A - d_B for
// the line of symmetry, of an along-gyrus coordinate for a rib).
#pragma once

#include <vector>

#include "anatomy/surface_point.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct LevelSetChain {
  std::vector<SurfacePoint> points;  // in order along the chain
  bool closed = false;               // a loop (the last point joins the first)
  // For an open chain: whether each end lies on a border edge of the mesh
  // (an edge of one triangle) rather than stopping at a degenerate spot.
  bool startOnBorder = false, endOnBorder = false;
};

// `value` is per vertex of `mesh` (#V).  Chains are in no particular order.
std::vector<LevelSetChain> levelSetPolylines(const TriangleMesh& mesh, const std::vector<double>& value);

}  // namespace bf
