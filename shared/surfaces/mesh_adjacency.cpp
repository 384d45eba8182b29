// Vertex adjacency in CSR form and k-ring collection (see mesh_adjacency.h).
#include "surfaces/mesh_adjacency.h"

#include <algorithm>

namespace bf {

MeshAdjacency buildMeshAdjacency(const TriangleMesh& mesh) {
  const int nv = static_cast<int>(mesh.vertices.size());
  const int nt = static_cast<int>(mesh.triangles.size());
  MeshAdjacency a;
  // Counting sort of triangle corners by vertex: incident triangles.
  a.triangleOffsets.assign(nv + 1, 0);
  for (const auto& t : mesh.triangles)
    for (int c = 0; c < 3; ++c) ++a.triangleOffsets[t[c] + 1];
  for (int v = 0; v < nv; ++v) a.triangleOffsets[v + 1] += a.triangleOffsets[v];
  a.vertexTriangles.resize(3 * static_cast<size_t>(nt));
  {
    std::vector<int> fill(a.triangleOffsets.begin(), a.triangleOffsets.end() - 1);
    for (int t = 0; t < nt; ++t)
      for (int c = 0; c < 3; ++c) a.vertexTriangles[fill[mesh.triangles[t][c]]++] = t;
  }
  // Neighbours: the other corners of the incident triangles, deduplicated.  An
  // edge (v, w) is interior when exactly two incident triangles of v contain w,
  // so counting the duplicates also finds boundary and non-manifold vertices
  // without a global edge table.
  a.neighbourOffsets.assign(nv + 1, 0);
  a.neighbours.reserve(3 * static_cast<size_t>(nt));
  a.boundary.assign(nv, 0);
  std::vector<int> corners;
  for (int v = 0; v < nv; ++v) {
    corners.clear();
    for (int i = a.triangleOffsets[v]; i < a.triangleOffsets[v + 1]; ++i) {
      const auto& t = mesh.triangles[a.vertexTriangles[i]];
      for (int c = 0; c < 3; ++c)
        if (t[c] != v) corners.push_back(t[c]);
    }
    std::sort(corners.begin(), corners.end());
    for (size_t i = 0; i < corners.size();) {
      size_t j = i;
      while (j < corners.size() && corners[j] == corners[i]) ++j;
      if (j - i != 2) a.boundary[v] = 1;
      a.neighbours.push_back(corners[i]);
      i = j;
    }
    a.neighbourOffsets[v + 1] = static_cast<int>(a.neighbours.size());
  }
  return a;
}

RingCollector::RingCollector(const MeshAdjacency& adjacency)
    : adjacency_(adjacency), stamp_(adjacency.neighbourOffsets.empty() ? 0 : adjacency.neighbourOffsets.size() - 1, 0) {}

void RingCollector::collect(int vertex, int rings, std::vector<int>& out) {
  out.clear();
  if (++current_ == 0) {  // stamp wrapped around: reset
    std::fill(stamp_.begin(), stamp_.end(), 0);
    current_ = 1;
  }
  stamp_[vertex] = current_;
  lastRingBegin_ = 0;
  // Ring 0 is the vertex itself, which is not reported: seed ring 1 directly.
  for (const int* w = adjacency_.neighboursBegin(vertex); w != adjacency_.neighboursEnd(vertex); ++w) {
    stamp_[*w] = current_;
    out.push_back(*w);
  }
  grow(rings - 1, out);
}

void RingCollector::grow(int more, std::vector<int>& out) {
  size_t begin = lastRingBegin_;
  for (int r = 0; r < more; ++r) {
    const size_t end = out.size();
    if (begin == end) break;  // the component is exhausted
    // Room for every candidate, then a branch-free append: each neighbour is
    // written at the end and kept (the end advanced) only if not yet visited,
    // since whether it was is unpredictable.  Same order as one push_back
    // per new vertex.
    size_t bound = end;
    for (size_t i = begin; i < end; ++i) bound += static_cast<size_t>(adjacency_.valence(out[i]));
    out.resize(bound);
    int* o = out.data();
    std::uint32_t* stamp = stamp_.data();
    const std::uint32_t current = current_;
    size_t n = end;
    for (size_t i = begin; i < end; ++i) {
      const int u = o[i];
      for (const int* w = adjacency_.neighboursBegin(u); w != adjacency_.neighboursEnd(u); ++w) {
        const int x = *w;
        o[n] = x;
        n += stamp[x] != current;
        stamp[x] = current;
      }
    }
    out.resize(n);
    begin = end;
  }
  lastRingBegin_ = begin;
}

}  // namespace bf
