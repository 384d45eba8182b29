// Side of a closed mesh by angle-weighted pseudo-normals (surfaces/pseudo_normal_side.h).
#include "surfaces/pseudo_normal_side.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/parallel.h"

namespace bf {

PseudoNormalSide::PseudoNormalSide(const TriangleMesh& mesh, const MeshAdjacency& adjacency)
    : mesh_(mesh), adjacency_(adjacency) {
  update();
}

void PseudoNormalSide::update() {
  const size_t nt = mesh_.triangles.size(), nv = mesh_.vertices.size();
  faceNormals_.resize(nt);
  parallelFor(nt, [&](size_t t) {
    const auto& f = mesh_.triangles[t];
    const Eigen::Vector3d n = (mesh_.vertices[f[1]] - mesh_.vertices[f[0]]).cross(mesh_.vertices[f[2]] - mesh_.vertices[f[0]]);
    const double length = n.norm();
    faceNormals_[t] = length > 0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::Zero();
  });
  // Per vertex, over its own triangles (no write shared between threads): the angle at the vertex weights its
  // face's normal, which makes the sum independent of how the surface around it is triangulated.
  vertexNormals_.assign(nv, Eigen::Vector3d::Zero());
  parallelFor(nv, [&](size_t v) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int k = adjacency_.triangleOffsets[v]; k < adjacency_.triangleOffsets[v + 1]; ++k) {
      const int t = adjacency_.vertexTriangles[k];
      const auto& f = mesh_.triangles[t];
      const int c = f[0] == static_cast<int>(v) ? 0 : f[1] == static_cast<int>(v) ? 1 : 2;
      const Eigen::Vector3d e1 = mesh_.vertices[f[(c + 1) % 3]] - mesh_.vertices[v];
      const Eigen::Vector3d e2 = mesh_.vertices[f[(c + 2) % 3]] - mesh_.vertices[v];
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      sum += angle * faceNormals_[t];
    }
    vertexNormals_[v] = sum;
  });
}

int PseudoNormalSide::across(int t, int a, int b) const {
  for (int k = adjacency_.triangleOffsets[a]; k < adjacency_.triangleOffsets[a + 1]; ++k) {
    const int u = adjacency_.vertexTriangles[k];
    if (u == t) continue;
    const auto& f = mesh_.triangles[u];
    if (f[0] == b || f[1] == b || f[2] == b) return u;
  }
  return -1;
}

int PseudoNormalSide::side(const Eigen::Vector3d& p, const ClosestPoint& c, double onMm) const {
  if (c.triangle < 0 || !(c.distance > onMm)) return 0;
  const auto& f = mesh_.triangles[c.triangle];
  // Ericson's walk gives exact zeros outside the face's interior region: the feature holding c.
  int zeros = 0, last = -1, other = -1;
  for (int k = 0; k < 3; ++k)
    if (c.barycentric[k] == 0) ++zeros, other = last, last = k;
  Eigen::Vector3d normal;
  if (zeros == 0) {
    normal = faceNormals_[c.triangle];
  } else if (zeros == 1) {
    const int a = f[(last + 1) % 3], b = f[(last + 2) % 3];
    const int u = across(c.triangle, a, b);
    if (u < 0) return 0;
    normal = faceNormals_[c.triangle] + faceNormals_[u];
  } else {
    // Two zeros: the vertex whose coordinate is not.
    const int k = 3 - last - other;
    normal = vertexNormals_[f[k]];
  }
  const Eigen::Vector3d away = p - c.point;
  const double dot = away.dot(normal), scale = away.norm() * normal.norm();
  if (!(scale > 0) || std::abs(dot) <= 1e-9 * scale) return 0;
  return dot < 0 ? 1 : -1;
}

}  // namespace bf
