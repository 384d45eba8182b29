// Implicit diffusion with the monotone cotangent Laplacian (surface_diffusion.h).
#include "surfaces/surface_diffusion.h"

#include <algorithm>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>

namespace bf {

struct SurfaceDiffusion::Impl {
  std::vector<double> area;  // per vertex, lumped
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> system;
};

SurfaceDiffusion::SurfaceDiffusion() : impl_(std::make_unique<Impl>()) {}
SurfaceDiffusion::~SurfaceDiffusion() = default;
SurfaceDiffusion::SurfaceDiffusion(SurfaceDiffusion&&) noexcept = default;
SurfaceDiffusion& SurfaceDiffusion::operator=(SurfaceDiffusion&&) noexcept = default;

Result<SurfaceDiffusion> SurfaceDiffusion::build(const TriangleMesh& mesh, double tau,
                                                 const std::vector<int>& fixed) {
  if (Status s = validateTriangleMesh(mesh); !s) return Result<SurfaceDiffusion>::failFrom(s);
  const int n = static_cast<int>(mesh.vertices.size());
  if (n == 0 || mesh.triangles.empty()) return Result<SurfaceDiffusion>::fail("surface diffusion: empty mesh");
  if (!(tau > 0)) return Result<SurfaceDiffusion>::fail("surface diffusion: tau must be positive");
  SurfaceDiffusion d;
  Impl& m = *d.impl_;
  m.area.assign(n, 0.0);
  std::vector<Eigen::Triplet<double>> weights;
  weights.reserve(mesh.triangles.size() * 3);
  for (const auto& tri : mesh.triangles) {
    const Eigen::Vector3d& p0 = mesh.vertices[tri[0]];
    const double doubleArea = (mesh.vertices[tri[1]] - p0).cross(mesh.vertices[tri[2]] - p0).norm();
    if (!(doubleArea > 0)) continue;
    for (int k = 0; k < 3; ++k) {
      const int i = tri[k], j = tri[(k + 1) % 3], o = tri[(k + 2) % 3];
      const double w = 0.5 * (mesh.vertices[i] - mesh.vertices[o]).dot(mesh.vertices[j] - mesh.vertices[o]) / doubleArea;
      weights.emplace_back(std::min(i, j), std::max(i, j), w);
      m.area[tri[k]] += doubleArea / 6;
    }
  }
  // Sum both triangles' cotangents per edge before dropping the negative
  // ones: an edge is only non-monotone when its two angles add up past 180.
  Eigen::SparseMatrix<double> upper(n, n);
  upper.setFromTriplets(weights.begin(), weights.end());
  double meanArea = 0;
  for (double a : m.area) meanArea += a;
  meanArea /= n;
  std::vector<double> diagonal(n, 0.0);
  std::vector<Eigen::Triplet<double>> entries;
  for (int k = 0; k < upper.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(upper, k); it; ++it) {
      const double w = std::max(0.0, it.value());
      if (w == 0 || it.row() == it.col()) continue;
      entries.emplace_back(it.row(), it.col(), -tau * w);
      entries.emplace_back(it.col(), it.row(), -tau * w);
      diagonal[it.row()] += tau * w;
      diagonal[it.col()] += tau * w;
    }
  for (int i = 0; i < n; ++i)
    if (m.area[i] <= 0) m.area[i] = 1e-6 * meanArea;  // vertices of degenerate triangles only
  // A fixed vertex's mass outweighs its row: g_i = f_i to 1e-8.
  for (int v : fixed)
    if (v >= 0 && v < n) m.area[v] = 1e8 * (m.area[v] + diagonal[v]);
  for (int i = 0; i < n; ++i) entries.emplace_back(i, i, m.area[i] + diagonal[i]);
  Eigen::SparseMatrix<double> system(n, n);
  system.setFromTriplets(entries.begin(), entries.end());
  m.system.compute(system);
  if (m.system.info() != Eigen::Success)
    return Result<SurfaceDiffusion>::fail("surface diffusion: factorisation failed (" + std::to_string(n) +
                                          " vertices)");
  return d;
}

std::vector<double> SurfaceDiffusion::apply(const std::vector<double>& field) const {
  const Impl& m = *impl_;
  const int n = static_cast<int>(m.area.size());
  Eigen::VectorXd rhs(n);
  for (int i = 0; i < n; ++i) rhs[i] = m.area[i] * field[i];
  const Eigen::VectorXd g = m.system.solve(rhs);
  return std::vector<double>(g.data(), g.data() + n);
}

}  // namespace bf
