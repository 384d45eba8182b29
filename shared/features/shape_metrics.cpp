// Gaussian and mean curvature, curvedness and shape index (see shape_metrics.h).
// Koenderink & van Doorn 1992; thesis Chapter III-C.
#include "features/shape_metrics.h"

#include <algorithm>
#include <cmath>

namespace bf {

double shapeIndexOf(double k1, double k2) {
  // atan2 with k1 - k2 >= 0 is atan((k1 + k2) / (k1 - k2)) without the division,
  // and gives +-pi/2 at umbilics and 0 at planar points.
  return (2.0 / M_PI) * std::atan2(k1 + k2, std::max(0.0, k1 - k2));
}

double curvednessOf(double k1, double k2) { return std::sqrt(0.5 * (k1 * k1 + k2 * k2)); }

ShapeMetrics shapeMetrics(const std::vector<double>& k1, const std::vector<double>& k2) {
  const size_t n = std::min(k1.size(), k2.size());
  ShapeMetrics m;
  m.mean.resize(n);
  m.gauss.resize(n);
  m.curvedness.resize(n);
  m.shapeIndex.resize(n);
  for (size_t v = 0; v < n; ++v) {
    m.mean[v] = 0.5 * (k1[v] + k2[v]);
    m.gauss[v] = k1[v] * k2[v];
    m.curvedness[v] = curvednessOf(k1[v], k2[v]);
    m.shapeIndex[v] = shapeIndexOf(k1[v], k2[v]);
  }
  return m;
}

}  // namespace bf
