// Mean value coordinates onto a regular polygon (see polygon_parameterization.h).
// w_ij = (tan(a/2) + tan(b/2)) / |x_j - x_i| with a, b the angles at i next
// to edge ij: positive for any non-degenerate triangle, so the map is
// one-to-one for a convex border (Floater 2003).  One sparse LU for u and v.
#include "macro/polygon_parameterization.h"

#include <cmath>
#include <unordered_set>

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>

namespace bf {

Status parameterizeOnPolygon(const TriangleMesh& mesh, const std::vector<int>& triangles, const std::vector<int>& border,
                             const std::vector<int>& cornerAt, std::unordered_map<int, Eigen::Vector2d>& uv) {
  const int n = static_cast<int>(cornerAt.size());
  if (n < 2) return Status::fail("a face needs at least 2 corners, got " + std::to_string(n));
  uv.clear();
  // Border: corners on the polygon, each side at arc length (n = 2: on half circles, still convex).
  const int m = static_cast<int>(border.size());
  auto corner = [&](int k) {
    const double a = 2 * M_PI * k / n;
    return Eigen::Vector2d(std::cos(a), std::sin(a));
  };
  for (int k = 0; k < n; ++k) {
    const int begin = cornerAt[k], end = k + 1 < n ? cornerAt[k + 1] : cornerAt[0] + m;
    double length = 0;
    for (int i = begin; i < end; ++i)
      length += (mesh.vertices[border[(i + 1) % m]] - mesh.vertices[border[i % m]]).norm();
    double s = 0;
    for (int i = begin; i < end; ++i) {
      const double t = length > 0 ? s / length : double(i - begin) / (end - begin);
      if (n == 2) {
        const double a = M_PI * (k + t);
        uv[border[i % m]] = Eigen::Vector2d(std::cos(a), std::sin(a));
      } else {
        uv[border[i % m]] = (1 - t) * corner(k) + t * corner((k + 1) % n);
      }
      s += (mesh.vertices[border[(i + 1) % m]] - mesh.vertices[border[i % m]]).norm();
    }
  }
  std::unordered_map<int, int> local;
  std::vector<int> interior;
  for (int t : triangles)
    for (int v : mesh.triangles[t])
      if (!uv.count(v) && !local.count(v)) {
        local[v] = static_cast<int>(interior.size());
        interior.push_back(v);
      }
  if (interior.empty()) return Status::ok();
  const int ni = static_cast<int>(interior.size());
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(ni, 2);
  std::vector<double> diagonal(ni, 0);
  auto angleAt = [&](int i, int j, int k) {  // angle at i of triangle (i, j, k)
    const Eigen::Vector3d a = mesh.vertices[j] - mesh.vertices[i], b = mesh.vertices[k] - mesh.vertices[i];
    return std::atan2(a.cross(b).norm(), a.dot(b));
  };
  for (int t : triangles) {
    const auto& tr = mesh.triangles[t];
    for (int c = 0; c < 3; ++c) {
      const int i = tr[c], j = tr[(c + 1) % 3], k = tr[(c + 2) % 3];
      auto it = local.find(i);
      if (it == local.end()) continue;
      // A flat triangle (an angle of pi, which the surfaces' float rounding can leave) would weigh infinitely:
      // its angle is capped, so the weight stays finite and positive.
      const double half = std::tan(std::min(angleAt(i, j, k), M_PI - 1e-3) / 2);
      // The angle at i in this triangle is next to edges ij and ik.
      for (int other : {j, k}) {
        const double len = std::max((mesh.vertices[other] - mesh.vertices[i]).norm(), 1e-9);
        const double w = half / len;
        diagonal[it->second] += w;
        auto jt = local.find(other);
        if (jt != local.end()) entries.emplace_back(it->second, jt->second, -w);
        else rhs.row(it->second) += w * uv[other].transpose();
      }
    }
  }
  for (int i = 0; i < ni; ++i) entries.emplace_back(i, i, diagonal[i]);
  Eigen::SparseMatrix<double> A(ni, ni);
  A.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) return Status::fail("the mean value system is singular");
  const Eigen::MatrixXd x = lu.solve(rhs);
  for (int i = 0; i < ni; ++i) {
    if (!std::isfinite(x(i, 0)) || !std::isfinite(x(i, 1))) return Status::fail("the mean value solve is not finite");
    uv[interior[i]] = x.row(i).transpose();
  }
  return Status::ok();
}

}  // namespace bf
