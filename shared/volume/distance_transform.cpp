// Felzenszwalb–Huttenlocher squared Euclidean distance transform (see header).
#include "volume/distance_transform.h"

#include <limits>
#include <vector>

namespace bf {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// One pass of the 1D transform along a line of n samples spaced h apart:
// d[q] = min_p (f[p] + h²(q-p)²).
void transformLine(const float* f, float* d, int n, double h, std::vector<int>& v, std::vector<double>& z) {
  const double h2 = h * h;
  int k = 0;
  int first = -1;
  for (int q = 0; q < n; ++q)
    if (f[q] < kInf) { first = q; break; }
  if (first < 0) {
    for (int q = 0; q < n; ++q) d[q] = kInf;
    return;
  }
  v[0] = first;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = first + 1; q < n; ++q) {
    if (!(f[q] < kInf)) continue;
    while (true) {
      int p = v[k];
      double s = ((f[q] + h2 * q * q) - (f[p] + h2 * static_cast<double>(p) * p)) / (2.0 * h2 * (q - p));
      if (s <= z[k]) {
        if (k == 0) {  // the new parabola dominates everything so far
          v[0] = q;
          z[1] = std::numeric_limits<double>::infinity();
          break;
        }
        --k;
        continue;
      }
      ++k;
      v[k] = q;
      z[k] = s;
      z[k + 1] = std::numeric_limits<double>::infinity();
      break;
    }
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    double dq = q - v[k];
    d[q] = static_cast<float>(h2 * dq * dq + f[v[k]]);
  }
}

}  // namespace

Volume<float> squaredDistanceTo(const MaskVolume& mask, uint8_t target) {
  Volume<float> dist = mask.like<float>(kInf);
  for (size_t s = 0; s < mask.size(); ++s)
    if (mask.data[s] == target) dist.data[s] = 0.0f;
  const Eigen::Vector3d h = mask.spacing();
  const int n[3] = {mask.dims[0], mask.dims[1], mask.dims[2]};
  const size_t stride[3] = {1, static_cast<size_t>(n[0]), static_cast<size_t>(n[0]) * n[1]};
  int maxLen = std::max(n[0], std::max(n[1], n[2]));
  std::vector<float> line(maxLen), out(maxLen);
  std::vector<int> v(maxLen);
  std::vector<double> z(maxLen + 1);
  for (int axis = 0; axis < 3; ++axis) {
    int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    for (int c2 = 0; c2 < n[a2]; ++c2)
      for (int c1 = 0; c1 < n[a1]; ++c1) {
        size_t base = c1 * stride[a1] + c2 * stride[a2];
        for (int q = 0; q < n[axis]; ++q) line[q] = dist.data[base + q * stride[axis]];
        transformLine(line.data(), out.data(), n[axis], h[axis], v, z);
        for (int q = 0; q < n[axis]; ++q) dist.data[base + q * stride[axis]] = out[q];
      }
  }
  return dist;
}

}  // namespace bf
