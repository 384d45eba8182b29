// The gyri of the refined white surface cut along their lines of symmetry
// and ribs into faces (thesis V-D, VI-B: the gyral line of symmetry divides
// a gyrus into its two slopes, the sectional cuts at sharp bends of it cut
// it across).  Each line, a polyline near the surface, becomes a chain of
// mesh edges: shortest edge paths between the vertices nearest to its
// points, inside the gyrus, continued at each end to the gyrus's border
// (the anatomy's lines end short of it), so it separates.  A line whose
// chain would leave a face that is not a disk (it touches another line or
// itself) is left out and counted.
#pragma once

#include <vector>

#include "anatomy/gyral_anatomy.h"
#include "macro/layout_mesh.h"

namespace bf {

struct GyralFaces {
  std::vector<int> faceOfTriangle;  // per triangle of the layout mesh: face id, -1 = non-neocortex
  std::vector<int> gyrusOfFace;     // per face: Gyrus::id
  std::vector<std::vector<int>> lineChains;  // every line kept, as its vertex chain (border to border)
  int linesKept = 0, linesDropped = 0;
  std::vector<int> droppedGyri;  // gyrus id of each line left out
};

// `layout`'s triangle labels are gyrus ids (label_border_refinement).  Lines are taken from
// gyri[].symmetryWhite and gyri[].ribs[].white.
GyralFaces cutGyraIntoFaces(const LayoutMesh& layout, const GyralAnatomy& anatomy);

// Faces of the triangles of `labels` (>= 0; < 0 is outside) separated by label changes and by the
// constrained edges; returns the face id per triangle (-1 outside) and the face count.
int labelFaces(const TriangleMesh& mesh, const std::vector<int>& labels,
               const std::vector<std::vector<int>>& chains, std::vector<int>& faceOfTriangle);

}  // namespace bf
