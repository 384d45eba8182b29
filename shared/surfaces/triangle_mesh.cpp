// Validation of TriangleMesh and its construction from flat arrays (see triangle_mesh.h).
#include "surfaces/triangle_mesh.h"

#include <cmath>
#include <string>

namespace bf {

Status validateTriangleMesh(const TriangleMesh& mesh) {
  for (size_t v = 0; v < mesh.vertices.size(); ++v)
    if (!mesh.vertices[v].allFinite()) return Status::fail("vertex " + std::to_string(v) + ": non-finite coordinate");
  const int n = static_cast<int>(mesh.vertices.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int c = 0; c < 3; ++c)
      if (tri[c] < 0 || tri[c] >= n)
        return Status::fail("triangle " + std::to_string(t) + ": vertex index " + std::to_string(tri[c]) +
                            " out of range (" + std::to_string(n) + " vertices)");
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      return Status::fail("triangle " + std::to_string(t) + ": repeats vertex (" + std::to_string(tri[0]) + ", " +
                          std::to_string(tri[1]) + ", " + std::to_string(tri[2]) + ")");
  }
  return Status::ok();
}

Result<TriangleMesh> triangleMeshFromArrays(const std::vector<double>& positions, const std::vector<int>& indices) {
  if (positions.size() % 3 != 0)
    return Result<TriangleMesh>::fail("positions: length " + std::to_string(positions.size()) + " is not a multiple of 3");
  if (indices.size() % 3 != 0)
    return Result<TriangleMesh>::fail("indices: length " + std::to_string(indices.size()) + " is not a multiple of 3");
  TriangleMesh mesh;
  mesh.vertices.resize(positions.size() / 3);
  for (size_t v = 0; v < mesh.vertices.size(); ++v)
    mesh.vertices[v] = Eigen::Vector3d(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]);
  mesh.triangles.resize(indices.size() / 3);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    mesh.triangles[t] = {indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]};
  if (Status s = validateTriangleMesh(mesh); !s) return Result<TriangleMesh>::failFrom(s);
  return mesh;
}

}  // namespace bf
