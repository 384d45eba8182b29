// The borders between labelled regions of a surface as polylines: the curve
// through the midpoints of the edges whose two ends carry different labels
// (and the centroids of the triangles where three labels meet), the dual of
// the vertex labelling, so that a border lies between the vertices of its two
// regions and its pieces are exactly the loops and arcs that separate them.
#pragma once

#include <vector>

#include "anatomy/gyral_anatomy.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct LabelBorder {
  int a = 0, b = 0;  // labels, a < b
  Polyline3 line;    // the pieces, concatenated, longest first
  std::vector<int> pieceStarts;  // index into `line` of each piece's first point
  double lengthMm = 0;           // total length of the pieces
  std::vector<int> vertices;     // vertices of a with a neighbour in b, and of b with one in a (ascending)
};

// One entry per pair of labels that share an edge, ordered by (a, b).  Pairs with label 0 (the excluded region)
// are included only when withExcluded.  `positions` (#V) may differ from mesh.vertices (a smoothed copy, or
// another surface with the same connectivity).
std::vector<LabelBorder> labelBorders(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& positions,
                                      const std::vector<int>& labels, bool withExcluded = false);

}  // namespace bf
