// Seeded watershed by priority flood; see gyral_watershed.h.
#include "anatomy/gyral_watershed.h"

#include <cstdint>
#include <functional>
#include <queue>
#include <utility>

namespace bf {

std::vector<int> seededWatershed(const MeshAdjacency& adjacency, const std::vector<double>& height,
                                 const std::vector<int>& seeds) {
  const int n = static_cast<int>(seeds.size());
  std::vector<int> label(seeds);
  // (height, the offering vertex's height, a tie-break, vertex, label offered): a vertex may be offered several
  // times; the first pop wins.  Offers of one vertex all carry its height, so where two fronts meet on a fundus the
  // vertex goes to the front that reached it first (the offer from the lower vertex, popped earlier), and where
  // both came from the same height (a fundus vertex between two mirror slopes) to a hashed coin: a tie-break by
  // label put every contested fundus vertex on the side of the smaller label, and one by vertex order on the side
  // of the lower ids; either moves a whole border half an edge into one gyrus.
  struct Entry {
    double height, from;
    uint64_t tie;
    int vertex, label;
    bool operator>(const Entry& o) const {
      if (height != o.height) return height > o.height;
      if (from != o.from) return from > o.from;
      return tie > o.tie;
    }
  };
  auto coin = [](int vertex, int label) {
    uint64_t x = (static_cast<uint64_t>(static_cast<uint32_t>(vertex)) << 32) ^ static_cast<uint32_t>(label);
    x ^= x >> 33, x *= 0xff51afd7ed558ccdULL, x ^= x >> 33, x *= 0xc4ceb9fe1a85ec53ULL, x ^= x >> 33;  // splitmix
    return x;
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  auto offerNeighbours = [&](int v) {
    for (const int* u = adjacency.neighboursBegin(v); u != adjacency.neighboursEnd(v); ++u)
      if (label[*u] == 0) queue.push({height[*u], height[v], coin(*u, label[v]), *u, label[v]});
  };
  for (int v = 0; v < n; ++v)
    if (seeds[v] > 0) offerNeighbours(v);
  while (!queue.empty()) {
    const int v = queue.top().vertex, l = queue.top().label;
    queue.pop();
    if (label[v] != 0) continue;
    label[v] = l;
    offerNeighbours(v);
  }
  for (int v = 0; v < n; ++v)
    if (label[v] < 0) label[v] = 0;
  return label;
}

}  // namespace bf
