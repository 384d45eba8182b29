// The shortest gaps between pieces (prism_refinement.h, shortestGaps): per
// pair of pieces, the closest pair of their boundary segments, which is where
// a channel or bridge is shortest.  The pairs within reach are found on a
// uniform grid (fixed-radius near neighbours; Bentley, Stanat & Williams 1977,
// "The complexity of finding fixed-radius near neighbors", IPL 6) because
// all pairs of a pial slab's boundary segments are far too many.
#include "reconstruct/prism_refinement.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <vector>

namespace bf::prism {
namespace {

double pointSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Eigen::Vector2d& at) {
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  at = a + t * d;
  return (at - p).norm();
}

// The gap between two segments that do not cross: the shortest of the four
// from an end of one to the other, its ends p (on a) and q (on b).
double segmentGap(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1, const Eigen::Vector2d& b0,
                  const Eigen::Vector2d& b1, Eigen::Vector2d& p, Eigen::Vector2d& q) {
  Eigen::Vector2d at, bt;
  p = a0, q = b0;
  double d = 1e300;
  const double d1 = pointSegment(a0, b0, b1, at), d2 = pointSegment(a1, b0, b1, bt);
  if (d1 < d) d = d1, p = a0, q = at;
  if (d2 < d) d = d2, p = a1, q = bt;
  const double d3 = pointSegment(b0, a0, a1, at), d4 = pointSegment(b1, a0, a1, bt);
  if (d3 < d) d = d3, p = at, q = b0;
  if (d4 < d) d = d4, p = bt, q = b1;
  return d;
}

// The segments within `reach` of each other, from a uniform grid of cells
// `reach` wide (fixed-radius near neighbours; Bentley, Stanat & Williams
// 1977) in place of all pairs: near(i) lists every j whose bounding box comes
// within reach of i's, in ascending order, so that a caller visiting them
// meets the pairs closer than reach in the order a loop over all pairs
// would, and keeps the same first of equal candidates.
class SegmentGrid {
 public:
  SegmentGrid(const std::vector<std::array<Eigen::Vector2d, 2>>& segments, double reach) : segments_(segments) {
    if (segments.empty()) return;
    lo_ = hi_ = segments[0][0];
    for (const auto& s : segments)
      for (const auto& p : s) lo_ = lo_.cwiseMin(p), hi_ = hi_.cwiseMax(p);
    const double extent = (hi_ - lo_).maxCoeff();
    // Rounding of the distances below: a pair at reach must not fall between cells.
    reach_ = reach * (1 + 1e-9) + 1e-9;
    if (!(reach_ < 1e300)) reach_ = 1e300;  // unbounded: one cell
    cell_ = std::max({reach_, extent / 512, 1e-9});
    nx_ = static_cast<int>((hi_.x() - lo_.x()) / cell_) + 1;
    ny_ = static_cast<int>((hi_.y() - lo_.y()) / cell_) + 1;
    cells_.resize(static_cast<size_t>(nx_) * ny_);
    for (size_t i = 0; i < segments.size(); ++i) {
      const auto [x0, y0, x1, y1] = range(segments[i], 0.0);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) cells_[static_cast<size_t>(y) * nx_ + x].push_back(static_cast<int>(i));
    }
  }
  void near(size_t i, std::vector<int>& out) const {
    out.clear();
    const auto [x0, y0, x1, y1] = range(segments_[i], reach_);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const auto& c = cells_[static_cast<size_t>(y) * nx_ + x];
        out.insert(out.end(), c.begin(), c.end());
      }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

 private:
  std::array<int, 4> range(const std::array<Eigen::Vector2d, 2>& s, double margin) const {
    auto index = [&](double v, double lo, int n) {  // clamped before the conversion: a margin may be infinite
      const double c = std::floor((v - lo) / cell_);
      return c < 0 ? 0 : c >= n - 1 ? n - 1 : static_cast<int>(c);
    };
    return {index(std::min(s[0].x(), s[1].x()) - margin, lo_.x(), nx_),
            index(std::min(s[0].y(), s[1].y()) - margin, lo_.y(), ny_),
            index(std::max(s[0].x(), s[1].x()) + margin, lo_.x(), nx_),
            index(std::max(s[0].y(), s[1].y()) + margin, lo_.y(), ny_)};
  }

  const std::vector<std::array<Eigen::Vector2d, 2>>& segments_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero(), hi_ = Eigen::Vector2d::Zero();
  double reach_ = 0, cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> cells_;
};

}  // namespace

void shortestGaps(const std::vector<GapSegment>& segments, int pieces, int skipLabel, bool bridge, double maxLength,
                  std::vector<ChannelCandidate>& out) {
  std::vector<std::array<Eigen::Vector2d, 2>> ends;
  for (const GapSegment& s : segments) ends.push_back({s.a, s.b});
  const SegmentGrid grid(ends, maxLength);
  std::unordered_map<long long, size_t> best;  // (piece x, piece y) -> candidate
  std::vector<int> near;
  for (size_t i = 0; i < segments.size(); ++i) {
    const GapSegment& s = segments[i];
    if (s.label < 0 || s.label == skipLabel) continue;
    grid.near(i, near);
    for (const int j : near) {
      const GapSegment& t = segments[j];
      if (t.group != s.group || t.piece == s.piece || t.label < 0 || t.label == s.label) continue;
      ChannelCandidate c{0.0, s.label, t.label, s.a, t.a, bridge};
      c.length = segmentGap(s.a, s.b, t.a, t.b, c.p, c.q);
      if (!(c.length > 1e-4) || c.length > maxLength) continue;
      const long long key = static_cast<long long>(std::min(s.piece, t.piece)) * pieces + std::max(s.piece, t.piece);
      auto [it, fresh] = best.emplace(key, out.size());
      if (fresh)
        out.push_back(c);
      else if (c.length < out[it->second].length)
        out[it->second] = c;
    }
  }
}

}  // namespace bf::prism
