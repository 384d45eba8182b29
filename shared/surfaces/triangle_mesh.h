// The triangle mesh passed between pipeline stages (surfaces -> features ->
// anatomy -> patches): plain indexed arrays, nothing else.  Per-vertex and
// per-triangle data live in separate arrays indexed like `vertices` and
// `triangles` (libigl / geometry-central style), so a stage adds data without
// touching this struct.  Adjacency: surfaces/mesh_adjacency.h.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "core/result.h"

namespace bf {

struct TriangleMesh {
  // Vertex positions, world mm (RAS for brain surfaces).  #V.
  std::vector<Eigen::Vector3d> vertices;
  // Vertex indices per triangle, #T.  Orientation: counter-clockwise seen from
  // outside, so (b - a) x (c - a) points out of the solid (the feature stage's
  // signs of curvature assume it; see features/principal_curvatures.h).
  std::vector<std::array<int, 3>> triangles;
};

// Checks what every consumer relies on: finite coordinates, indices in
// [0, #V), three distinct vertices per triangle.  The message names the first
// offending vertex or triangle.  Zero-area triangles and non-manifold edges
// are allowed (algorithms document how they treat them).
Status validateTriangleMesh(const TriangleMesh& mesh);

// From flat arrays (the WASM/JS form): `positions` is 3 #V doubles
// (x0 y0 z0 x1 ...), `indices` 3 #T vertex indices.  Validated as above.
Result<TriangleMesh> triangleMeshFromArrays(const std::vector<double>& positions, const std::vector<int>& indices);

}  // namespace bf
