// Directional derivatives of the principal curvatures along their directions
// (see extremality.h).  Thesis Chapter III-C/D; Monga & Benayoun 1995.
#include "features/extremality.h"

#include <cmath>
#include <string>

#include <Eigen/Cholesky>

namespace bf {

Result<Extremality> extremality(const TriangleMesh& mesh, const MeshAdjacency& adjacency,
                                const PrincipalCurvatures& pc, const NeighbourhoodOptions& neighbourhood) {
  if (Status s = validateNeighbourhoodOptions(neighbourhood); !s) return Result<Extremality>::failFrom(s);
  const int nv = static_cast<int>(mesh.vertices.size());
  if (pc.k1.size() != static_cast<size_t>(nv) || pc.direction1.size() != 3 * static_cast<size_t>(nv))
    return Result<Extremality>::fail("curvatures are for " + std::to_string(pc.k1.size()) + " vertices, the mesh has " +
                                     std::to_string(nv));
  Extremality out;
  out.eMax.assign(nv, 0.0);
  out.eMin.assign(nv, 0.0);
  out.eMaxRate.assign(nv, 0.0);
  out.eMinRate.assign(nv, 0.0);
  NeighbourhoodCollector collector(mesh, adjacency, neighbourhood);
  std::vector<int> nb;
  using Vec5 = Eigen::Matrix<double, 5, 1>;
  using Mat5 = Eigen::Matrix<double, 5, 5>;
  for (int v = 0; v < nv; ++v) {
    collector.collect(v, nb);
    if (nb.size() < 5) continue;
    const Eigen::Vector3d t1(pc.direction1[3 * v], pc.direction1[3 * v + 1], pc.direction1[3 * v + 2]);
    const Eigen::Vector3d t2(pc.direction2[3 * v], pc.direction2[3 * v + 1], pc.direction2[3 * v + 2]);
    const Eigen::Vector3d& p = mesh.vertices[v];
    double scale2 = 0.0;
    for (int w : nb) {
      const Eigen::Vector3d x = mesh.vertices[w] - p;
      scale2 += x.dot(t1) * x.dot(t1) + x.dot(t2) * x.dot(t2);
    }
    const double scale = std::sqrt(scale2 / nb.size());
    if (!(scale > 0.0) || !std::isfinite(scale)) continue;
    Mat5 m = Mat5::Zero();
    Vec5 r1 = Vec5::Zero(), r2 = Vec5::Zero();
    for (int w : nb) {
      const Eigen::Vector3d x = mesh.vertices[w] - p;
      const double a = x.dot(t1) / scale, b = x.dot(t2) / scale;
      Vec5 row;
      row << a, b, 0.5 * a * a, a * b, 0.5 * b * b;
      m.selfadjointView<Eigen::Lower>().rankUpdate(row);
      r1 += row * (pc.k1[w] - pc.k1[v]);
      r2 += row * (pc.k2[w] - pc.k2[v]);
    }
    m = m.selfadjointView<Eigen::Lower>();
    const double maxDiag = m.diagonal().maxCoeff();
    m.diagonal().array() += 1e-10 * m.trace() / 5.0;
    Eigen::LLT<Mat5> llt(m);
    if (llt.info() != Eigen::Success) continue;
    const auto& l = llt.matrixLLT();
    double minPivot = l(0, 0) * l(0, 0);
    for (int i = 1; i < 5; ++i) minPivot = std::min(minPivot, l(i, i) * l(i, i));
    if (minPivot < 1e-8 * maxDiag) continue;  // the ring does not span a quadratic: no estimate
    const Vec5 g1 = llt.solve(r1), g2 = llt.solve(r2);
    // Unscale: first derivatives / scale, second derivatives / scale^2.
    const double eMax = g1[0] / scale, eMin = g2[1] / scale;
    const double eMaxRate = g1[2] / (scale * scale), eMinRate = g2[4] / (scale * scale);
    if (!std::isfinite(eMax) || !std::isfinite(eMin) || !std::isfinite(eMaxRate) || !std::isfinite(eMinRate)) continue;
    out.eMax[v] = eMax;
    out.eMin[v] = eMin;
    out.eMaxRate[v] = eMaxRate;
    out.eMinRate[v] = eMinRate;
  }
  return out;
}

}  // namespace bf
