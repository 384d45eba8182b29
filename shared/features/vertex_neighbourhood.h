// The neighbourhood ("platelets", thesis III-B step 1) over which local fits
// are made: a k-ring, or the vertices within a radius of the centre.
//
// Radius R: the vertices within Euclidean distance R of the centre that are
// connected to it through such vertices (a breadth-first search that stops at
// the sphere).  For R small against the radius of curvature this is the
// geodesic disc of radius R, without Dijkstra's overestimate of geodesic
// distance along zig-zag edge paths, and it never jumps across a sulcus to
// the facing bank as a plain Euclidean ball would.
//
// Either way, a neighbourhood with fewer than minNeighbours vertices (low
// valence, boundaries, coarse meshes against a small R) is grown ring by ring,
// at most kMaxExtraRings times; the caller is told that it was.
#pragma once

#include <vector>

#include "surfaces/mesh_adjacency.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct NeighbourhoodOptions {
  int rings = 2;          // k-ring, 1..4; used when radius <= 0
  double radius = 0.0;    // > 0: radius neighbourhood (mm)
  int minNeighbours = 5;  // a 5-parameter fit needs 5 points
};

constexpr int kMaxExtraRings = 3;

class NeighbourhoodCollector {
 public:
  NeighbourhoodCollector(const TriangleMesh& mesh, const MeshAdjacency& adjacency, const NeighbourhoodOptions& options);
  // Fills `out` (cleared first) with the neighbourhood of `vertex` (the vertex
  // itself excluded).  Returns the number of extra rings added (0 normally).
  int collect(int vertex, std::vector<int>& out);

 private:
  const TriangleMesh& mesh_;
  const MeshAdjacency& adjacency_;
  NeighbourhoodOptions options_;
  RingCollector rings_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t current_ = 0;
};

}  // namespace bf
