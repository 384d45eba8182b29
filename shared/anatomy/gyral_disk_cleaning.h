// Every gyrus one topological disk (thesis V-D: a macro element maps onto the
// unit square, so its gyrus must be a disk).  On a genus-0 surface a vertex
// region that is connected and whose complement is connected is a disk: the
// curve separating the two (through the mid-edges of the triangles that have
// both) is then a single closed loop.  So the cleaning merges each fragment
// (a component but the largest) into the label around it, and fills each
// hole (a component of the complement but the largest) with the gyrus, until
// both hold for every label.  The excluded region (label 0, non-neocortex)
// may have several components; only its specks are merged.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "surfaces/mesh_adjacency.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct DiskCleaning {
  int fragmentsMerged = 0;      // components moved into a neighbouring label
  int holesFilled = 0;          // enclosed complement components given to the gyrus around them (or, where one
                                // holds a whole other gyrus, the gyrus around cut open to it along a shortest path)
  int verticesRelabelled = 0;
  int rounds = 0;
  std::vector<std::pair<int, int>> swallowed;  // (label, the label it vanished into): labels left with no vertex
  bool disks = false;                          // every positive label connected with a connected complement
};

// labels: per vertex, 0 = excluded, > 0 a gyrus.  vertexArea: per vertex (mm², a third of each incident
// triangle).  Components of label 0 smaller than minExcludedAreaMm2 are merged like fragments.
DiskCleaning makeGyriDisks(const TriangleMesh& mesh, const MeshAdjacency& adjacency, const std::vector<double>& vertexArea,
                           std::vector<int>& labels, double minExcludedAreaMm2);

// Whether every positive label is one connected region separated from the rest by a single closed curve (on a
// genus-0 surface: a disk), the check alone.
bool gyriAreDisks(const TriangleMesh& mesh, const MeshAdjacency& adjacency, const std::vector<int>& labels);

}  // namespace bf
