// One gyrus cut out of a labelled surface as a mesh of its own: the triangles
// whose three vertices carry the gyrus's label (largest edge-connected piece),
// with the map back to the surface's vertex ids and the border loop.  The
// gyral lines are computed on this piece, so that every geodesic stays inside
// the gyrus and the work per gyrus is proportional to its size, not to the
// hemisphere's.
#pragma once

#include <vector>

#include "core/result.h"
#include "surfaces/mesh_adjacency.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct GyralRegion {
  TriangleMesh mesh;          // local vertex ids 0..n-1, the surface's orientation
  std::vector<int> toGlobal;  // local id -> the surface's vertex id (n)
  // The outer border loop, local ids in order (the last joins the first);
  // with the interior on the left, seen from outside (counter-clockwise).
  std::vector<int> border;
  int holeCount = 0;       // further border loops (a gyrus is a disk: normally 0)
  int islandVertices = 0;  // vertices of other labels enclosed by the gyrus, included in the piece
};

// `labels` is per vertex of `mesh` (#V).  Islands of other labels that the
// gyrus encloses are included (their vertices keep their labels; holeCount
// then counts the holes left).  Fails when the gyrus has no triangle or no
// border (a closed piece).
Result<GyralRegion> gyralRegion(const TriangleMesh& mesh, const MeshAdjacency& adjacency,
                                const std::vector<int>& labels, int gyrus);

}  // namespace bf
