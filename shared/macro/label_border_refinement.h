// The white surface refined so that the borders between gyri run along mesh
// edges: every edge whose two ends carry different labels is split at its
// midpoint, so each piece of a triangle holds vertices of one label only and
// takes it (the borders of anatomy.json pass through the same midpoints).
// The macro-element layout (thesis V-C, mapped templates) cuts its sides
// into this mesh; the anatomy's vertices stay first and unmoved.
#pragma once

#include <vector>

#include "macro/layout_mesh.h"

namespace bf {

// `vertexLabels`: #V, 0 = non-neocortex.  The result's triangle labels are the labels of the pieces.
LayoutMesh refineAlongLabelBorders(const TriangleMesh& mesh, const std::vector<int>& vertexLabels);

}  // namespace bf
