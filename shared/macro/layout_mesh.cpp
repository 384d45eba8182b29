// The editable white surface of the macro-element layout: edge and triangle
// splits with a half-edge map kept current (see layout_mesh.h).
#include "macro/layout_mesh.h"

#include <algorithm>
#include <map>
#include <tuple>

#include "core/edge_key.h"

namespace bf {

LayoutMesh::LayoutMesh(TriangleMesh mesh, std::vector<int> labels)
    : mesh_(std::move(mesh)), labels_(std::move(labels)) {
  inputVertices_ = static_cast<int>(mesh_.vertices.size());
  origins_.resize(mesh_.vertices.size());
  for (int v = 0; v < inputVertices_; ++v) {
    origins_[v].vertex[0] = v;
    origins_[v].weight[0] = 1;
  }
  halfEdges_.reserve(mesh_.triangles.size() * 4);
  for (int t = 0; t < static_cast<int>(mesh_.triangles.size()); ++t) {
    const auto& tr = mesh_.triangles[t];
    for (int k = 0; k < 3; ++k) halfEdges_[directedEdgeKey(tr[k], tr[(k + 1) % 3])] = t;
  }
}

int LayoutMesh::triangleOf(int a, int b) const {
  auto it = halfEdges_.find(directedEdgeKey(a, b));
  return it == halfEdges_.end() ? -1 : it->second;
}

int LayoutMesh::addVertex(const int* from, const double* weights, int count) {
  // The origin of a combination of vertices is the combination of their origins; the supports stay
  // inside one input triangle because every edit happens inside one.
  std::map<int, double> merged;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < count; ++i) {
    p += weights[i] * mesh_.vertices[from[i]];
    const VertexOrigin& o = origins_[from[i]];
    for (int k = 0; k < 3; ++k)
      if (o.vertex[k] >= 0) merged[o.vertex[k]] += weights[i] * o.weight[k];
  }
  VertexOrigin origin;
  int k = 0;
  // More than three would mean an edit across input triangles; keep the three heaviest then.
  std::vector<std::pair<double, int>> byWeight;
  for (const auto& [v, w] : merged) byWeight.push_back({-w, v});
  std::sort(byWeight.begin(), byWeight.end());
  double total = 0;
  for (; k < 3 && k < static_cast<int>(byWeight.size()); ++k) {
    origin.vertex[k] = byWeight[k].second;
    origin.weight[k] = -byWeight[k].first;
    total += origin.weight[k];
  }
  for (int i = 0; i < k; ++i) origin.weight[i] /= total;
  const int id = static_cast<int>(mesh_.vertices.size());
  mesh_.vertices.push_back(p);
  origins_.push_back(origin);
  if (hook_) hook_(hookContext_, id, from, weights, count);
  return id;
}

void LayoutMesh::setTriangle(int tri, int a, int b, int c) {
  const auto& old = mesh_.triangles[tri];
  for (int k = 0; k < 3; ++k) {
    auto it = halfEdges_.find(directedEdgeKey(old[k], old[(k + 1) % 3]));
    if (it != halfEdges_.end() && it->second == tri) halfEdges_.erase(it);
  }
  mesh_.triangles[tri] = {a, b, c};
  halfEdges_[directedEdgeKey(a, b)] = tri;
  halfEdges_[directedEdgeKey(b, c)] = tri;
  halfEdges_[directedEdgeKey(c, a)] = tri;
}

int LayoutMesh::addTriangle(int a, int b, int c, int label) {
  const int tri = static_cast<int>(mesh_.triangles.size());
  mesh_.triangles.push_back({a, b, c});
  labels_.push_back(label);
  halfEdges_[directedEdgeKey(a, b)] = tri;
  halfEdges_[directedEdgeKey(b, c)] = tri;
  halfEdges_[directedEdgeKey(c, a)] = tri;
  return tri;
}

int LayoutMesh::splitEdge(int a, int b, double t) {
  const int t0 = triangleOf(a, b), t1 = triangleOf(b, a);
  const int from[2] = {a, b};
  const double w[2] = {1 - t, t};
  const int m = addVertex(from, w, 2);
  // Each triangle (a, b, x) becomes (a, m, x) and (m, b, x): same orientation, same plane.
  for (const auto& [tri, p, q] : {std::tuple{t0, a, b}, std::tuple{t1, b, a}}) {
    if (tri < 0) continue;
    const auto tr = mesh_.triangles[tri];
    int k = 0;
    while (tr[k] != p) ++k;
    const int x = tr[(k + 2) % 3];
    setTriangle(tri, p, m, x);
    addTriangle(m, q, x, labels_[tri]);
  }
  return m;
}

int LayoutMesh::splitTriangle(int tri, const Eigen::Vector3d& barycentric) {
  const auto tr = mesh_.triangles[tri];
  const int from[3] = {tr[0], tr[1], tr[2]};
  const double w[3] = {barycentric[0], barycentric[1], barycentric[2]};
  const int m = addVertex(from, w, 3);
  setTriangle(tri, tr[0], tr[1], m);
  addTriangle(tr[1], tr[2], m, labels_[tri]);
  addTriangle(tr[2], tr[0], m, labels_[tri]);
  return m;
}

}  // namespace bf
