// Point location by a uniform grid of element boxes and Newton's method
// (header: elements/point_location.h).
#include "elements/point_location.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace bf {

PointLocator::PointLocator(const HexModel& model) : model_(model) {
  const size_t n = model.elements.size();
  boxes_.resize(n);
  Eigen::AlignedBox3d all;
  std::vector<double> sizes(n);
  for (size_t i = 0; i < n; ++i) {
    Eigen::AlignedBox3d b;
    for (int node : model.elements[i].nodes) b.extend(model.nodes[node]);
    // A cubic Lagrange interpolant overshoots its nodes' hull by a fraction of a node spacing; 10 % of the
    // box is ample for elements of positive Jacobian.
    const Eigen::Vector3d pad = Eigen::Vector3d::Constant(0.1 * b.sizes().maxCoeff() + 1e-9);
    b.min() -= pad;
    b.max() += pad;
    boxes_[i] = b;
    all.extend(b);
    sizes[i] = b.sizes().maxCoeff();
  }
  if (n == 0) return;
  std::nth_element(sizes.begin(), sizes.begin() + n / 2, sizes.end());
  origin_ = all.min();
  cell_ = std::max(sizes[n / 2], 1e-6);
  // Keep the grid within a few cells per element (memory), coarsening the cell if needed.
  // (In doubles first: a model spread over 1e15 mm would overflow the int counts.)
  for (;;) {
    double cells = 1;
    for (int d = 0; d < 3; ++d) cells *= std::max(1.0, std::ceil(all.sizes()[d] / cell_));
    if (cells <= 8.0 * n + 64) break;
    cell_ *= 1.25;
  }
  for (int d = 0; d < 3; ++d) dims_[d] = static_cast<int>(std::max(1.0, std::ceil(all.sizes()[d] / cell_)));
  auto range = [&](const Eigen::AlignedBox3d& b, std::array<int, 3>& lo, std::array<int, 3>& hi) {
    for (int d = 0; d < 3; ++d) {
      const double top = dims_[d] - 1;
      lo[d] = static_cast<int>(std::clamp(std::floor((b.min()[d] - origin_[d]) / cell_), 0.0, top));
      hi[d] = static_cast<int>(std::clamp(std::floor((b.max()[d] - origin_[d]) / cell_), 0.0, top));
    }
  };
  const size_t cells = static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2];
  cellStart_.assign(cells + 1, 0);
  std::array<int, 3> lo, hi;
  for (size_t i = 0; i < n; ++i) {
    range(boxes_[i], lo, hi);
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x)
          ++cellStart_[x + dims_[0] * (y + static_cast<size_t>(dims_[1]) * z) + 1];
  }
  for (size_t c = 0; c < cells; ++c) cellStart_[c + 1] += cellStart_[c];
  cellElements_.resize(cellStart_[cells]);
  std::vector<int> fill(cellStart_.begin(), cellStart_.end() - 1);
  for (size_t i = 0; i < n; ++i) {
    range(boxes_[i], lo, hi);
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x)
          cellElements_[fill[x + dims_[0] * (y + static_cast<size_t>(dims_[1]) * z)]++] = static_cast<int>(i);
  }
}

template <class Visit>
void PointLocator::candidates(const Eigen::Vector3d& x, Visit&& visit) const {
  if (cellStart_.empty()) return;
  std::array<int, 3> c;
  for (int d = 0; d < 3; ++d) {
    const double f = std::floor((x[d] - origin_[d]) / cell_);
    if (!(f >= 0 && f < dims_[d])) return;
    c[d] = static_cast<int>(f);
  }
  const size_t cell = c[0] + dims_[0] * (c[1] + static_cast<size_t>(dims_[1]) * c[2]);
  for (int k = cellStart_[cell]; k < cellStart_[cell + 1]; ++k) {
    const int i = cellElements_[k];
    if (boxes_[i].contains(x) && !visit(i)) return;
  }
}

bool PointLocator::invert(int element, const Eigen::Vector3d& x, Eigen::Vector3d& p, double tolerance) const {
  const ElementNodes nodes = elementNodes(model_, model_.elements[element - 1]);
  p = Eigen::Vector3d::Constant(0.5);
  const double scale = boxes_[element - 1].sizes().maxCoeff();
  for (int it = 0; it < 30; ++it) {
    const TricubicSample s = sampleTricubic(nodes, p);
    const Eigen::Vector3d r = s.x - x;
    if (r.norm() <= 1e-10 * std::max(scale, 1.0)) break;
    const double det = s.jacobian.determinant();
    if (!(std::abs(det) > 0)) return false;
    Eigen::Vector3d step = s.jacobian.inverse() * r;
    // Damped: a step longer than the cube would leave the map's meaningful range.
    const double len = step.lpNorm<Eigen::Infinity>();
    if (len > 0.5) step *= 0.5 / len;
    p -= step;
    if (!(p.minCoeff() > -0.6 && p.maxCoeff() < 1.6)) return false;
    if (it == 29) return false;
  }
  if (!(p.minCoeff() >= -tolerance && p.maxCoeff() <= 1 + tolerance)) return false;
  p = p.cwiseMax(0.0).cwiseMin(1.0);
  return true;
}

Location PointLocator::locate(const Eigen::Vector3d& x, double tolerance) const {
  Location best;
  candidates(x, [&](int i) {
    Eigen::Vector3d p;
    const int id = i + 1;
    if ((best.element == 0 || id < best.element) && invert(id, x, p, tolerance)) {
      best.element = id;
      best.local = p;
    }
    return true;
  });
  return best;
}

std::vector<Location> PointLocator::locateAll(const Eigen::Vector3d& x, double tolerance) const {
  std::vector<Location> out;
  candidates(x, [&](int i) {
    Eigen::Vector3d p;
    if (invert(i + 1, x, p, tolerance)) out.push_back({i + 1, p});
    return true;
  });
  std::sort(out.begin(), out.end(),
            [](const Location& a, const Location& b) { return a.element < b.element; });
  return out;
}

}  // namespace bf
