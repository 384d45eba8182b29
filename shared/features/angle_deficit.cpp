// Angle deficit 2 pi - sum(beta_i) (see angle_deficit.h); thesis Chapter III-C.
#include "features/angle_deficit.h"

#include <cmath>

#include <Eigen/Geometry>

namespace bf {

std::vector<double> angleDeficits(const TriangleMesh& mesh, const MeshAdjacency& adjacency) {
  const size_t nv = mesh.vertices.size();
  std::vector<double> sum(nv, 0.0);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = mesh.vertices[t[k]];
      const Eigen::Vector3d e1 = mesh.vertices[t[(k + 1) % 3]] - p, e2 = mesh.vertices[t[(k + 2) % 3]] - p;
      sum[t[k]] += std::atan2(e1.cross(e2).norm(), e1.dot(e2));
    }
  std::vector<double> out(nv, 0.0);
  for (size_t v = 0; v < nv; ++v) {
    if (adjacency.valence(static_cast<int>(v)) == 0) continue;
    out[v] = (adjacency.boundary[v] ? M_PI : 2.0 * M_PI) - sum[v];
  }
  return out;
}

}  // namespace bf
