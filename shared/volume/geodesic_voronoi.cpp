// Multi-source breadth-first label propagation (see header).
#include "volume/geodesic_voronoi.h"

#include <vector>

namespace bf {

VoronoiPartition geodesicVoronoi(const LabelVolume& seeds, const MaskVolume& domain) {
  VoronoiPartition out{seeds.like<int32_t>(0), seeds.like<uint16_t>(65535)};
  const int nx = seeds.dims[0], ny = seeds.dims[1], nz = seeds.dims[2];
  std::vector<uint32_t> frontier, next;
  for (size_t s = 0; s < seeds.size(); ++s)
    if (seeds.data[s] && domain.data[s]) {
      out.label.data[s] = seeds.data[s];
      out.steps.data[s] = 0;
      frontier.push_back(static_cast<uint32_t>(s));
    }
  const long sz = static_cast<long>(nx) * ny;
  uint16_t step = 0;
  while (!frontier.empty()) {
    if (step < 65534) ++step;
    next.clear();
    for (uint32_t v : frontier) {
      int i = static_cast<int>(v % nx), j = static_cast<int>((v / nx) % ny), k = static_cast<int>(v / sz);
      const int32_t lab = out.label.data[v];
      auto visit = [&](bool ok, long off) {
        if (!ok) return;
        size_t w = static_cast<size_t>(static_cast<long>(v) + off);
        if (domain.data[w] && out.label.data[w] == 0) {
          out.label.data[w] = lab;
          out.steps.data[w] = step;
          next.push_back(static_cast<uint32_t>(w));
        }
      };
      visit(i > 0, -1);
      visit(i + 1 < nx, 1);
      visit(j > 0, -nx);
      visit(j + 1 < ny, nx);
      visit(k > 0, -sz);
      visit(k + 1 < nz, sz);
    }
    frontier.swap(next);
  }
  return out;
}

}  // namespace bf
