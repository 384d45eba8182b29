// The region graph's links from one slab (see region_graph.h).
#include "reconstruct/region_graph.h"

#include <algorithm>
#include <cstdint>

#include "core/edge_key.h"
#include "core/union_find.h"

namespace bf {

std::vector<int> lateralSignature(const SlabSet& set, const std::vector<std::array<int, 3>>& faces, int k,
                                  int firstNew) {
  auto sectionOf = [&](int g) { return g < firstNew ? set.section[g] : -1; };
  // Dense local numbering by sorting, not hashing: this runs on every
  // slab that the tunnel cuts and channels compare with its prisms.
  std::vector<std::array<int, 3>> lateral;
  for (const auto& t : faces) {
    const int s = sectionOf(t[0]);
    if (s >= 0 && s == sectionOf(t[1]) && s == sectionOf(t[2])) continue;
    lateral.push_back(t);
  }
  std::vector<int> ids;
  ids.reserve(3 * lateral.size());
  for (const auto& t : lateral) ids.insert(ids.end(), t.begin(), t.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  auto local = [&](int g) {
    return static_cast<int>(std::lower_bound(ids.begin(), ids.end(), g) - ids.begin());
  };
  UnionFind pieceSets(static_cast<int>(ids.size()));
  auto find = [&](int x) { return pieceSets.find(x); };
  std::vector<std::array<int, 3>> dense(lateral.size());
  for (size_t f = 0; f < lateral.size(); ++f) {
    for (int i = 0; i < 3; ++i) dense[f][i] = local(lateral[f][i]);
    pieceSets.unite(dense[f][0], dense[f][1]);
    pieceSets.unite(dense[f][0], dense[f][2]);
  }
  // Pieces numbered by the first contour (in section order) they bound.
  std::vector<int> piece(ids.size(), -1), signature;
  int pieces = 0;
  for (int j : {k, k + 1})
    for (const auto& c : set.sections[j].contours) {
      const int g = set.base[j] + c.front();
      const auto at = std::lower_bound(ids.begin(), ids.end(), g);
      if (at == ids.end() || *at != g) {
        signature.push_back(pieces++);  // a contour with no lateral face: a piece of its own, without faces
        continue;
      }
      int& p = piece[find(static_cast<int>(at - ids.begin()))];
      if (p < 0) p = pieces++;
      signature.push_back(p);
    }
  // Euler characteristic per piece: V - E + F.
  std::vector<long long> chi(pieces, 0);
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * dense.size());
  for (const auto& t : dense) {
    const int p = piece[find(t[0])];
    if (p < 0) return {-1};  // a closed piece bounding no contour: never the same topology
    chi[p] += 1;
    for (int i = 0; i < 3; ++i) edges.push_back(edgeKey(t[i], t[(i + 1) % 3]));
  }
  for (size_t v = 0; v < ids.size(); ++v) chi[piece[find(static_cast<int>(v))]] += 1;
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (std::uint64_t e : edges) chi[piece[find(edgeKeyFirst(e))]] -= 1;
  for (long long c : chi) signature.push_back(static_cast<int>(c));
  return signature;
}

}  // namespace bf
