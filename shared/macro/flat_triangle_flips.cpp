// Lawson flips of exactly flat triangles (see flat_triangle_flips.h).
#include "macro/flat_triangle_flips.h"

#include <Eigen/Geometry>
#include <unordered_map>

#include "core/edge_key.h"

namespace bf {

int flipFlatTriangles(TriangleMesh& mesh, int* left) {
  auto flat = [&](int a, int b, int c) {
    return (mesh.vertices[b] - mesh.vertices[a]).cross(mesh.vertices[c] - mesh.vertices[a]).squaredNorm() == 0;
  };
  std::unordered_map<std::uint64_t, int> half;
  half.reserve(mesh.triangles.size() * 3);
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t)
    for (int k = 0; k < 3; ++k) half[directedEdgeKey(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3])] = t;
  int flips = 0, stuck = 0;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const auto tr = mesh.triangles[t];
    if (!flat(tr[0], tr[1], tr[2])) continue;
    int k = 0;
    double longest = -1;
    for (int e = 0; e < 3; ++e) {
      const double l = (mesh.vertices[tr[(e + 1) % 3]] - mesh.vertices[tr[e]]).squaredNorm();
      if (l > longest) longest = l, k = e;
    }
    const int a = tr[k], b = tr[(k + 1) % 3], c = tr[(k + 2) % 3];
    auto it = half.find(directedEdgeKey(b, a));
    if (it == half.end()) {
      ++stuck;
      continue;
    }
    const int u = it->second;
    int d = -1;
    for (int v : mesh.triangles[u])
      if (v != a && v != b) d = v;
    if (d < 0 || half.count(directedEdgeKey(c, d)) || half.count(directedEdgeKey(d, c)) || flat(a, d, c) ||
        flat(d, b, c)) {
      ++stuck;
      continue;
    }
    // (a, b, c) + (b, a, d) -> (a, d, c) + (d, b, c): the quad a d b c split along c d.
    for (int tri : {t, u})
      for (int e = 0; e < 3; ++e) half.erase(directedEdgeKey(mesh.triangles[tri][e], mesh.triangles[tri][(e + 1) % 3]));
    mesh.triangles[t] = {a, d, c};
    mesh.triangles[u] = {d, b, c};
    for (int tri : {t, u})
      for (int e = 0; e < 3; ++e) half[directedEdgeKey(mesh.triangles[tri][e], mesh.triangles[tri][(e + 1) % 3])] = tri;
    ++flips;
  }
  if (left) *left = stuck;
  return flips;
}

}  // namespace bf
