// Fundus test of gyral borders; see sulcal_fundus.h.
#include "anatomy/sulcal_fundus.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

#include <Eigen/Eigenvalues>

namespace bf {
namespace {

// Vertices within `radius` of a source along mesh edges, with their distances (edge-path: an over-estimate of
// the geodesic by a few per cent, which only narrows the search slightly).  Reuses its arrays across calls.
class BallSearch {
 public:
  // Sized for a mesh of n vertices; keeps its arrays when already so (one search per thread serves every border
  // of a surface, where a fresh array of a million distances per border cost more than the searches).
  void resize(size_t n) {
    if (best_.size() == n) return;
    best_.assign(n, std::numeric_limits<double>::infinity());
    touched_.clear();
  }
  void collect(const MeshAdjacency& adjacency, const std::vector<Eigen::Vector3d>& positions, int source, double radius,
               std::vector<std::pair<int, double>>& out) {
    out.clear();
    for (int v : touched_) best_[v] = std::numeric_limits<double>::infinity();
    touched_.clear();
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
    queue.push({0.0, source});
    best_[source] = 0;
    touched_.push_back(source);
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > best_[v]) continue;
      out.push_back({v, d});
      for (const int* u = adjacency.neighboursBegin(v); u != adjacency.neighboursEnd(v); ++u) {
        const double nd = d + (positions[*u] - positions[v]).norm();
        if (nd > radius || nd >= best_[*u]) continue;
        if (best_[*u] == std::numeric_limits<double>::infinity()) touched_.push_back(*u);
        best_[*u] = nd;
        queue.push({nd, *u});
      }
    }
  }

 private:
  std::vector<double> best_;
  std::vector<int> touched_;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

FundusVerdict fundusVerdict(const MeshAdjacency& adjacency, const std::vector<Eigen::Vector3d>& positions,
                            const std::vector<int>& labels, const std::vector<double>& depth,
                            const LabelBorder& border, const FundusOptions& options) {
  FundusVerdict verdict;
  std::vector<std::pair<int, double>> ball;
  thread_local BallSearch search;
  search.resize(positions.size());
  std::vector<double> rises;
  int valleys = 0, samples = 0;
  const double reach = std::max(options.radiusMm, options.deepestRadiusMm);
  const size_t stride = std::max<size_t>(1, border.vertices.size() / std::max(1, options.maxSamples));
  for (size_t i = 0; i < border.vertices.size(); i += stride) {
    const int v = border.vertices[i];
    search.collect(adjacency, positions, v, reach, ball);
    double shallowA = std::numeric_limits<double>::infinity(), shallowB = shallowA;
    int deepest = v;
    std::vector<Eigen::Vector3d> alongBorder;
    for (const auto& [u, d] : ball) {
      if (d <= options.radiusMm) {
        if (labels[u] == border.a) shallowA = std::min(shallowA, depth[u]);
        if (labels[u] == border.b) shallowB = std::min(shallowB, depth[u]);
      }
      if (d <= options.deepestRadiusMm && (labels[u] == border.a || labels[u] == border.b)) {
        if (depth[u] > depth[deepest]) deepest = u;
        if (std::binary_search(border.vertices.begin(), border.vertices.end(), u)) alongBorder.push_back(positions[u]);
      }
    }
    if (!std::isfinite(shallowA) || !std::isfinite(shallowB)) continue;
    ++samples;
    const double rise = std::min(depth[v] - shallowA, depth[v] - shallowB);
    rises.push_back(rise);
    if (rise >= options.minRiseMm) ++valleys;
    // The border's local direction (principal axis of its nearby vertices); the offset is what is left of the
    // step to the deepest vertex once its component along the border is removed.
    Eigen::Vector3d step = positions[deepest] - positions[v];
    if (alongBorder.size() >= 3) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& p : alongBorder) mean += p;
      mean /= static_cast<double>(alongBorder.size());
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (const auto& p : alongBorder) cov += (p - mean) * (p - mean).transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      const Eigen::Vector3d tangent = eig.eigenvectors().col(2);
      step -= step.dot(tangent) * tangent;
    }
    verdict.deepestOffsetMm.push_back(step.norm());
  }
  verdict.fraction = samples ? static_cast<double>(valleys) / samples : 0;
  verdict.medianRiseMm = median(rises);
  verdict.onFundus = samples > 0 && verdict.fraction >= options.minFraction;
  return verdict;
}

}  // namespace bf
