// Midpoint splits of the edges between labels (see label_border_refinement.h).
// Only input edges are split, and a piece of a split triangle always keeps
// at least one input vertex; its input vertices share one label (the edge
// between two of different labels was split), which the piece takes.
#include "macro/label_border_refinement.h"

namespace bf {

LayoutMesh refineAlongLabelBorders(const TriangleMesh& mesh, const std::vector<int>& vertexLabels) {
  LayoutMesh layout(mesh, std::vector<int>(mesh.triangles.size(), 0));
  const int n = static_cast<int>(mesh.vertices.size());
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      // Each edge once (from its lower end), and only while it is still an edge.
      if (a < b && vertexLabels[a] != vertexLabels[b] && layout.triangleOf(a, b) >= 0) layout.splitEdge(a, b, 0.5);
    }
  auto& labels = layout.labels();
  const auto& tris = layout.mesh().triangles;
  for (size_t t = 0; t < tris.size(); ++t)
    for (int v : tris[t])
      if (v < n) {
        labels[t] = vertexLabels[v];
        break;
      }
  return layout;
}

}  // namespace bf
