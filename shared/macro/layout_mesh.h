// The white surface while the macro-element layout is cut into it (thesis
// V-C: the mapped templates need every template side to be a chain of mesh
// edges).  Edits only split edges and triangles in their planes, so the
// surface stays the same point set: closed, manifold, oriented and free of
// self-intersections if the input was.  Every vertex keeps its origin, a
// convex combination of at most three vertices of the input mesh (all in
// one input triangle), so per-vertex fields of the input (the columns'
// pial ends) carry over by the same weights.
#pragma once

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "surfaces/triangle_mesh.h"

namespace bf {

struct VertexOrigin {
  std::array<int, 3> vertex{-1, -1, -1};  // input vertex ids, -1 unused
  std::array<double, 3> weight{0, 0, 0};
};

class LayoutMesh {
 public:
  // `labels`: one int per triangle, carried to the pieces of a split triangle.
  LayoutMesh(TriangleMesh mesh, std::vector<int> labels);

  const TriangleMesh& mesh() const { return mesh_; }
  const std::vector<int>& labels() const { return labels_; }
  std::vector<int>& labels() { return labels_; }
  const std::vector<VertexOrigin>& origins() const { return origins_; }
  int inputVertexCount() const { return inputVertices_; }
  int vertexCount() const { return static_cast<int>(mesh_.vertices.size()); }
  int triangleCount() const { return static_cast<int>(mesh_.triangles.size()); }

  // The triangle holding the half-edge a -> b, or -1 (a border of the mesh, or no such edge).
  int triangleOf(int a, int b) const;
  // Splits edge {a, b} at a + t (b - a), 0 < t < 1, and its one or two triangles in two each;
  // returns the new vertex.  The pieces keep their triangle's label.
  int splitEdge(int a, int b, double t);
  // Splits triangle `tri` at barycentric (w0, w1, w2) (all > 0) into three; returns the new vertex.
  int splitTriangle(int tri, const Eigen::Vector3d& barycentric);
  // Observers told of every new vertex (its id and the two or three vertices and weights it interpolates),
  // so callers can carry their own per-vertex data (a parameterization) along.
  using VertexHook = void (*)(void* context, int vertex, const int* from, const double* weights, int count);
  void setVertexHook(VertexHook hook, void* context) {
    hook_ = hook;
    hookContext_ = context;
  }

  // Interpolates a per-input-vertex field at a vertex by its origin.
  template <class T>
  T interpolate(const std::vector<T>& perInputVertex, int v) const {
    const VertexOrigin& o = origins_[v];
    T sum = perInputVertex[o.vertex[0]] * o.weight[0];
    for (int k = 1; k < 3; ++k)
      if (o.vertex[k] >= 0) sum += perInputVertex[o.vertex[k]] * o.weight[k];
    return sum;
  }

 private:
  int addVertex(const int* from, const double* weights, int count);
  void setTriangle(int tri, int a, int b, int c);
  int addTriangle(int a, int b, int c, int label);

  TriangleMesh mesh_;
  std::vector<int> labels_;
  std::vector<VertexOrigin> origins_;
  int inputVertices_ = 0;
  std::unordered_map<std::uint64_t, int> halfEdges_;
  VertexHook hook_ = nullptr;
  void* hookContext_ = nullptr;
};

}  // namespace bf
