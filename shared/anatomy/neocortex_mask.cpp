// Smoothed neocortex mask; see neocortex_mask.h.
#include "anatomy/neocortex_mask.h"

namespace bf {

std::vector<uint8_t> smoothedMask(const MeshAdjacency& adjacency, const std::vector<uint8_t>& inside, int iterations) {
  const size_t n = inside.size();
  std::vector<double> a(n), b(n);
  for (size_t v = 0; v < n; ++v) a[v] = inside[v] ? 1.0 : 0.0;
  for (int it = 0; it < iterations; ++it) {
    for (size_t v = 0; v < n; ++v) {
      const int valence = adjacency.valence(static_cast<int>(v));
      if (valence == 0) {
        b[v] = a[v];
        continue;
      }
      double mean = 0;
      for (const int* u = adjacency.neighboursBegin(static_cast<int>(v)); u != adjacency.neighboursEnd(static_cast<int>(v)); ++u)
        mean += a[*u];
      b[v] = 0.5 * a[v] + 0.5 * mean / valence;
    }
    a.swap(b);
  }
  std::vector<uint8_t> out(n);
  for (size_t v = 0; v < n; ++v) out[v] = a[v] >= 0.5;
  return out;
}

}  // namespace bf
