// The region graph's links from one slab (see region_graph.h).
#include "reconstruct/region_graph.h"

#include <algorithm>
#include <cstdint>

#include "core/edge_key.h"
#include "core/union_find.h"

namespace bf {

LateralPieces::LateralPieces(const std::vector<std::array<int, 3>>& slabFaces,
                             const std::function<bool(const std::array<int, 3>&)>& inPlane) {
  std::vector<std::array<int, 3>> lateral;
  for (const auto& t : slabFaces)
    if (!inPlane(t)) lateral.push_back(t);
  ids.reserve(3 * lateral.size());
  for (const auto& t : lateral) ids.insert(ids.end(), t.begin(), t.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  sets = UnionFind(static_cast<int>(ids.size()));
  faces.resize(lateral.size());
  edges.reserve(3 * lateral.size());
  for (size_t f = 0; f < lateral.size(); ++f) {
    for (int i = 0; i < 3; ++i) faces[f][i] = local(lateral[f][i]);
    sets.unite(faces[f][0], faces[f][1]);
    sets.unite(faces[f][0], faces[f][2]);
    for (int i = 0; i < 3; ++i) edges.push_back(edgeKey(faces[f][i], faces[f][(i + 1) % 3]));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
}

int LateralPieces::local(int g) const {
  const auto at = std::lower_bound(ids.begin(), ids.end(), g);
  return at == ids.end() || *at != g ? -1 : static_cast<int>(at - ids.begin());
}

std::vector<int> lateralSignature(const SlabSet& set, const std::vector<std::array<int, 3>>& faces, int k,
                                  int firstNew) {
  auto sectionOf = [&](int g) { return g < firstNew ? set.section[g] : -1; };
  LateralPieces lateral(faces, [&](const std::array<int, 3>& t) {
    const int s = sectionOf(t[0]);
    return s >= 0 && s == sectionOf(t[1]) && s == sectionOf(t[2]);
  });
  auto find = [&](int x) { return lateral.sets.find(x); };
  // Pieces numbered by the first contour (in section order) they bound.
  std::vector<int> piece(lateral.ids.size(), -1), signature;
  int pieces = 0;
  for (int j : {k, k + 1})
    for (const auto& c : set.sections[j].contours) {
      const int at = lateral.local(set.base[j] + c.front());
      if (at < 0) {
        signature.push_back(pieces++);  // a contour with no lateral face: a piece of its own, without faces
        continue;
      }
      int& p = piece[find(at)];
      if (p < 0) p = pieces++;
      signature.push_back(p);
    }
  // Euler characteristic per piece: V - E + F.
  std::vector<long long> chi(pieces, 0);
  for (const auto& t : lateral.faces) {
    const int p = piece[find(t[0])];
    if (p < 0) return {-1};  // a closed piece bounding no contour: never the same topology
    chi[p] += 1;
  }
  for (size_t v = 0; v < lateral.ids.size(); ++v) chi[piece[find(static_cast<int>(v))]] += 1;
  for (std::uint64_t e : lateral.edges) chi[piece[find(edgeKeyFirst(e))]] -= 1;
  for (long long c : chi) signature.push_back(static_cast<int>(c));
  return signature;
}

}  // namespace bf
