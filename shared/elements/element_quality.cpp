// Scaled Jacobian and sampled Jacobian of hexahedral elements (header:
// elements/element_quality.h).
#include "elements/element_quality.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "core/parallel.h"

namespace bf {

double hexScaledJacobian(const std::array<Eigen::Vector3d, 8>& x) {
  // Corner i's three edges in the right-handed order of VTK's hexahedron (Verdict's node_pos table).
  static const int kEdges[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                                   {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
  auto unitDet = [](Eigen::Vector3d a, Eigen::Vector3d b, Eigen::Vector3d c) {
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    if (la <= std::numeric_limits<double>::min() || lb <= std::numeric_limits<double>::min() ||
        lc <= std::numeric_limits<double>::min())
      return std::numeric_limits<double>::quiet_NaN();
    return a.dot(b.cross(c)) / (la * lb * lc);
  };
  // Principal axes (Verdict: X1, X2, X3 from the face centres' differences, unnormalized sums).
  const Eigen::Vector3d x1 = (x[1] - x[0]) + (x[2] - x[3]) + (x[5] - x[4]) + (x[6] - x[7]);
  const Eigen::Vector3d x2 = (x[3] - x[0]) + (x[2] - x[1]) + (x[7] - x[4]) + (x[6] - x[5]);
  const Eigen::Vector3d x3 = (x[4] - x[0]) + (x[5] - x[1]) + (x[6] - x[2]) + (x[7] - x[3]);
  double best = unitDet(x1, x2, x3);
  if (std::isnan(best)) return 0.0;  // Verdict returns 0 for a collapsed element
  for (int i = 0; i < 8; ++i) {
    const double d = unitDet(x[kEdges[i][0]] - x[i], x[kEdges[i][1]] - x[i], x[kEdges[i][2]] - x[i]);
    if (std::isnan(d)) return 0.0;
    best = std::min(best, d);
  }
  return std::clamp(best, -1.0, 1.0);
}

double minTricubicJacobian(const ElementNodes& nodes) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j)
      for (int k = 0; k <= 4; ++k)
        best = std::min(best, sampleTricubic(nodes, Eigen::Vector3d(i / 4.0, j / 4.0, k / 4.0)).jacobian.determinant());
  return best;
}

QualityReport measureElementQuality(HexModel& model, const Progress& progress) {
  const size_t n = model.elements.size();
  std::atomic<size_t> done{0};
  parallelFor(n, [&](size_t i) {
    HexElement& e = model.elements[i];
    const ElementNodes nodes = elementNodes(model, e);
    std::array<Eigen::Vector3d, 8> corners;
    for (int c = 0; c < 8; ++c) corners[c] = nodes[HexModel::kCornerNodes[c]];
    e.scaledJacobian = hexScaledJacobian(corners);
    e.minJacobian = minTricubicJacobian(nodes);
    e.volume = tricubicVolume(nodes);
    if (++done % 4096 == 0) progress.report("elements: quality", static_cast<double>(done) / n);
  });
  QualityReport r;
  if (n == 0) return r;
  std::vector<double> sj(n);
  r.minJacobian = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const auto& e = model.elements[i];
    sj[i] = e.scaledJacobian;
    r.volume += e.volume;
    r.minJacobian = std::min(r.minJacobian, e.minJacobian);
    if (!(e.minJacobian > 0)) {
      if (!r.inverted) r.firstInverted = e.id;
      ++r.inverted;
    }
  }
  std::sort(sj.begin(), sj.end());
  auto quantile = [&](double q) { return sj[static_cast<size_t>(std::floor(q * (n - 1) + 0.5))]; };
  r.minScaledJacobian = sj.front();
  r.p5ScaledJacobian = quantile(0.05);
  r.medianScaledJacobian = quantile(0.5);
  return r;
}

}  // namespace bf
