// Depth below the convex hull; see sulcal_depth.h.
#include "anatomy/sulcal_depth.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "core/parallel.h"

namespace bf {

std::vector<double> depthBelowHull(const std::vector<Eigen::Vector3d>& points, const std::vector<HullPlane>& hull,
                                   double bucketMm) {
  std::vector<double> depth(points.size(), std::numeric_limits<double>::infinity());
  if (hull.empty() || points.empty()) return depth;
  // Buckets: a point's depth is within the bucket's half diagonal r of the plane distance of the bucket centre,
  // so only planes with d_i(centre) <= min_j d_j(centre) + 2 r can be nearest for any point of the bucket.
  std::unordered_map<long long, std::vector<int>> buckets;
  auto keyOf = [&](const Eigen::Vector3d& p) {
    const long long i = static_cast<long long>(std::floor(p.x() / bucketMm)) + (1 << 20);
    const long long j = static_cast<long long>(std::floor(p.y() / bucketMm)) + (1 << 20);
    const long long k = static_cast<long long>(std::floor(p.z() / bucketMm)) + (1 << 20);
    return (i << 42) | (j << 21) | k;
  };
  for (size_t p = 0; p < points.size(); ++p) buckets[keyOf(points[p])].push_back(static_cast<int>(p));
  std::vector<const std::vector<int>*> lists;
  lists.reserve(buckets.size());
  for (const auto& [key, list] : buckets) lists.push_back(&list);
  const double radius = 0.5 * std::sqrt(3.0) * bucketMm;

  auto range = [&](size_t begin, size_t end) {
    std::vector<int> candidates;
    std::vector<double> centreDistance(hull.size());
    for (size_t b = begin; b < end; ++b) {
      const std::vector<int>& list = *lists[b];
      const Eigen::Vector3d& any = points[list.front()];
      const Eigen::Vector3d centre((std::floor(any.x() / bucketMm) + 0.5) * bucketMm,
                                   (std::floor(any.y() / bucketMm) + 0.5) * bucketMm,
                                   (std::floor(any.z() / bucketMm) + 0.5) * bucketMm);
      double nearest = std::numeric_limits<double>::infinity();
      for (size_t h = 0; h < hull.size(); ++h) {
        centreDistance[h] = hull[h].offset - hull[h].normal.dot(centre);
        nearest = std::min(nearest, centreDistance[h]);
      }
      candidates.clear();
      for (size_t h = 0; h < hull.size(); ++h)
        if (centreDistance[h] <= nearest + 2 * radius) candidates.push_back(static_cast<int>(h));
      for (int p : list) {
        double d = std::numeric_limits<double>::infinity();
        for (int h : candidates) d = std::min(d, hull[h].offset - hull[h].normal.dot(points[p]));
        depth[p] = d;
      }
    }
  };
  const size_t half = lists.size() / 2;
  parallelInvoke({[&] { range(0, half); }, [&] { range(half, lists.size()); }});
  return depth;
}

}  // namespace bf
