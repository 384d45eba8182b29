// Points located in the (u,v) triangles of a map onto the unit square (an
// element's square map): a bucket grid over the triangles' boxes, and the
// triangle holding a point with its barycentric weights, so the
// piecewise-linear element can be sampled at any (u, v) (the fitting grids of
// the macro-element stage, thesis IV-D: data on a rectangular grid).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace bf {

class UvLocator {
 public:
  UvLocator(const std::vector<Eigen::Vector2d>& uv, const std::vector<std::array<int, 3>>& tris) : uv_(uv), tris_(tris) {
    n_ = std::max(1, static_cast<int>(std::sqrt(tris.size() / 2.0)));
    cells_.resize(n_ * n_);
    for (int t = 0; t < static_cast<int>(tris.size()); ++t) {
      Eigen::Vector2d lo = uv[tris[t][0]], hi = lo;
      for (int k = 1; k < 3; ++k) lo = lo.cwiseMin(uv[tris[t][k]]), hi = hi.cwiseMax(uv[tris[t][k]]);
      const int i0 = cell(lo.x()), i1 = cell(hi.x()), j0 = cell(lo.y()), j1 = cell(hi.y());
      for (int i = i0; i <= i1; ++i)
        for (int j = j0; j <= j1; ++j) cells_[i * n_ + j].push_back(t);
    }
  }
  // The triangle holding p and its barycentric weights (the nearest one by its weights at the border).
  // `minWeight` (optional): the unclamped smallest weight, negative when p lies outside every triangle.
  std::pair<int, Eigen::Vector3d> locate(const Eigen::Vector2d& p, double* minWeight = nullptr) const {
    int best = -1;
    double bestMin = -std::numeric_limits<double>::infinity();
    Eigen::Vector3d bestW(1, 0, 0);
    const int ci = cell(p.x()), cj = cell(p.y());
    for (int ring = 0; ring <= n_ && best < 0; ++ring) {
      for (int i = std::max(0, ci - ring); i <= std::min(n_ - 1, ci + ring); ++i)
        for (int j = std::max(0, cj - ring); j <= std::min(n_ - 1, cj + ring); ++j) {
          if (std::max(std::abs(i - ci), std::abs(j - cj)) != ring) continue;
          for (int t : cells_[i * n_ + j]) {
            const Eigen::Vector2d a = uv_[tris_[t][0]], b = uv_[tris_[t][1]], c = uv_[tris_[t][2]];
            const double area = cross(b - a, c - a);
            if (!(area > 0)) continue;
            const Eigen::Vector3d w(cross(b - p, c - p) / area, cross(c - p, a - p) / area, cross(a - p, b - p) / area);
            if (w.minCoeff() > bestMin) bestMin = w.minCoeff(), best = t, bestW = w;
          }
        }
      if (bestMin >= -1e-9) break;
      if (best >= 0 && ring >= 1) break;
    }
    if (minWeight) *minWeight = bestMin;
    const Eigen::Vector3d w = bestW.cwiseMax(0.0);
    return {best, w / w.sum()};
  }

 private:
  static double cross(const Eigen::Vector2d& x, const Eigen::Vector2d& y) { return x.x() * y.y() - x.y() * y.x(); }
  int cell(double x) const { return std::clamp(static_cast<int>(x * n_), 0, n_ - 1); }
  const std::vector<Eigen::Vector2d>& uv_;
  const std::vector<std::array<int, 3>>& tris_;
  int n_ = 1;
  std::vector<std::vector<int>> cells_;
};


}  // namespace bf
