// Vertex adjacency of a TriangleMesh in compressed (CSR) arrays: neighbours,
// incident triangles, boundary vertices; and k-ring neighbourhoods.
// Built in O(#T) without a global edge sort, so it costs little next to the
// per-vertex work of the feature stage.
#pragma once

#include <cstdint>
#include <vector>

#include "surfaces/triangle_mesh.h"

namespace bf {

struct MeshAdjacency {
  // Neighbours of vertex v (vertices sharing an edge with v), in no particular
  // order: neighbours[neighbourOffsets[v] .. neighbourOffsets[v + 1]).  #V + 1 offsets.
  std::vector<int> neighbourOffsets, neighbours;
  // Triangles incident to v: vertexTriangles[triangleOffsets[v] .. triangleOffsets[v + 1]).
  std::vector<int> triangleOffsets, vertexTriangles;
  // 1 when v lies on an edge used by exactly one triangle (a mesh boundary)
  // or by more than two (a non-manifold edge); 0 otherwise.  #V.
  std::vector<std::uint8_t> boundary;

  int valence(int v) const { return neighbourOffsets[v + 1] - neighbourOffsets[v]; }
  const int* neighboursBegin(int v) const { return neighbours.data() + neighbourOffsets[v]; }
  const int* neighboursEnd(int v) const { return neighbours.data() + neighbourOffsets[v + 1]; }
};

// The mesh must be valid (validateTriangleMesh).  Isolated vertices get no neighbours.
MeshAdjacency buildMeshAdjacency(const TriangleMesh& mesh);

// Breadth-first k-ring neighbourhoods with a reusable visit stamp, so one
// collection costs O(size of the ring), not O(#V).  Not thread-safe: one per thread.
class RingCollector {
 public:
  explicit RingCollector(const MeshAdjacency& adjacency);
  // Vertices at edge distance 1..rings from `vertex` (the vertex itself
  // excluded), nearest rings first.  `out` is cleared first.
  void collect(int vertex, int rings, std::vector<int>& out);
  // Adds `more` rings to the neighbourhood of the last collect() (same `out`),
  // used to grow a neighbourhood that is too small for a fit.
  void grow(int more, std::vector<int>& out);

 private:
  const MeshAdjacency& adjacency_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t current_ = 0;
  size_t lastRingBegin_ = 0;  // start in `out` of the outermost ring of the last collection
};

}  // namespace bf
