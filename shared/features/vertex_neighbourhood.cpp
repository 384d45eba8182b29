// k-ring and radius neighbourhoods with growth to a minimum size (see vertex_neighbourhood.h).
#include "features/vertex_neighbourhood.h"

#include <algorithm>

namespace bf {

NeighbourhoodCollector::NeighbourhoodCollector(const TriangleMesh& mesh, const MeshAdjacency& adjacency,
                                               const NeighbourhoodOptions& options)
    : mesh_(mesh), adjacency_(adjacency), options_(options), rings_(adjacency) {
  if (options_.radius > 0.0) stamp_.assign(mesh.vertices.size(), 0);
}

int NeighbourhoodCollector::collect(int vertex, std::vector<int>& out) {
  if (!(options_.radius > 0.0)) {
    rings_.collect(vertex, std::max(1, options_.rings), out);
    int extra = 0;
    while (static_cast<int>(out.size()) < options_.minNeighbours && extra < kMaxExtraRings) {
      const size_t before = out.size();
      rings_.grow(1, out);
      ++extra;
      if (out.size() == before) break;  // the whole component is already in
    }
    return extra;
  }
  // Radius: breadth-first search restricted to the ball.
  out.clear();
  if (++current_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    current_ = 1;
  }
  const Eigen::Vector3d& centre = mesh_.vertices[vertex];
  const double r2 = options_.radius * options_.radius;
  stamp_[vertex] = current_;
  size_t head = 0;
  auto visitNeighbours = [&](int u) {
    for (const int* w = adjacency_.neighboursBegin(u); w != adjacency_.neighboursEnd(u); ++w) {
      if (stamp_[*w] == current_) continue;
      if ((mesh_.vertices[*w] - centre).squaredNorm() > r2) continue;
      stamp_[*w] = current_;
      out.push_back(*w);
    }
  };
  visitNeighbours(vertex);
  while (head < out.size()) visitNeighbours(out[head++]);
  if (static_cast<int>(out.size()) >= options_.minNeighbours) return 0;
  // Too few within R: fall back to rings, the smallest that is large enough.
  rings_.collect(vertex, 1, out);
  int extra = 0;
  while (static_cast<int>(out.size()) < options_.minNeighbours && extra < kMaxExtraRings) {
    const size_t before = out.size();
    rings_.grow(1, out);
    ++extra;
    if (out.size() == before) break;
  }
  return extra + 1;
}

}  // namespace bf
