// Seeded watershed by priority flood; see gyral_watershed.h.
#include "anatomy/gyral_watershed.h"

#include <functional>
#include <queue>
#include <utility>

namespace bf {

std::vector<int> seededWatershed(const MeshAdjacency& adjacency, const std::vector<double>& height,
                                 const std::vector<int>& seeds) {
  const int n = static_cast<int>(seeds.size());
  std::vector<int> label(seeds);
  // (height, vertex, label offered): a vertex may be offered several times; the first pop wins.
  using Entry = std::pair<double, std::pair<int, int>>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  auto offerNeighbours = [&](int v) {
    for (const int* u = adjacency.neighboursBegin(v); u != adjacency.neighboursEnd(v); ++u)
      if (label[*u] == 0) queue.push({height[*u], {*u, label[v]}});
  };
  for (int v = 0; v < n; ++v)
    if (seeds[v] > 0) offerNeighbours(v);
  while (!queue.empty()) {
    const auto [h, vl] = queue.top();
    queue.pop();
    const auto [v, l] = vl;
    if (label[v] != 0) continue;
    label[v] = l;
    offerNeighbours(v);
  }
  for (int v = 0; v < n; ++v)
    if (label[v] < 0) label[v] = 0;
  return label;
}

}  // namespace bf
