// Per-vertex unit normals of a triangle mesh, the z axis of the local frame in
// which the osculating paraboloid is fitted (thesis Chapter III-B, step 2).
//
// kAngle (default): incident face normals weighted by the corner angle at the
// vertex (Thuermer & Wuethrich 1998, "Computing vertex normals from polygonal
// facets"): independent of how a fan is split into triangles, which matters on
// irregular meshes.  kArea: weighted by triangle area (the unnormalised cross
// products summed), the classic choice; biased towards large triangles.
// Zero-area triangles get zero weight in both.
#pragma once

#include <cstdint>
#include <vector>

#include "surfaces/triangle_mesh.h"

namespace bf {

enum class NormalWeighting { kAngle, kArea };

struct VertexNormals {
  std::vector<double> normals;     // 3 #V, unit, outward for counter-clockwise triangles
  std::vector<std::uint8_t> fallback;  // #V: 1 where no incident triangle has area and (0, 0, 1) was used
};

VertexNormals vertexNormals(const TriangleMesh& mesh, NormalWeighting weighting = NormalWeighting::kAngle);

}  // namespace bf
