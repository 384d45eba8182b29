// Angle- or area-weighted vertex normals (see vertex_normals.h).
// Thuermer & Wuethrich 1998, "Computing vertex normals from polygonal facets".
#include "features/vertex_normals.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace bf {

VertexNormals vertexNormals(const TriangleMesh& mesh, NormalWeighting weighting) {
  const size_t nv = mesh.vertices.size();
  std::vector<Eigen::Vector3d> sum(nv, Eigen::Vector3d::Zero());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    const double twiceArea = cross.norm();
    if (!(twiceArea > 0.0)) continue;  // degenerate: no direction to contribute
    if (weighting == NormalWeighting::kArea) {
      for (int k = 0; k < 3; ++k) sum[t[k]] += cross;
      continue;
    }
    const Eigen::Vector3d unit = cross / twiceArea;
    const Eigen::Vector3d* p[3] = {&a, &b, &c};
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e1 = *p[(k + 1) % 3] - *p[k], e2 = *p[(k + 2) % 3] - *p[k];
      // atan2 of |e1 x e2| and e1.e2 is accurate for angles near 0 and pi, unlike acos.
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      sum[t[k]] += angle * unit;
    }
  }
  VertexNormals out;
  out.normals.resize(3 * nv);
  out.fallback.assign(nv, 0);
  for (size_t v = 0; v < nv; ++v) {
    const double len = sum[v].norm();
    Eigen::Vector3d n = len > 0.0 && std::isfinite(len) ? Eigen::Vector3d(sum[v] / len) : Eigen::Vector3d(0, 0, 1);
    if (!(len > 0.0) || !std::isfinite(len)) out.fallback[v] = 1;
    for (int k = 0; k < 3; ++k) out.normals[3 * v + k] = n[k];
  }
  return out;
}

}  // namespace bf
