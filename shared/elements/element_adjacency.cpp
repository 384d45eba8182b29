// Face adjacency of hexahedral elements by their shared corner nodes
// (header: elements/element_adjacency.h).
#include "elements/element_adjacency.h"

#include <algorithm>
#include <string>
#include <unordered_map>

namespace bf {

std::array<int, 4> hexFaceCorners(HexFace face) {
  // Outward: w = 0 faces the white (-w), so it is walked clockwise in (u, v).
  switch (face) {
    case HexFace::White: return {0, 12, 15, 3};
    case HexFace::Pial: return {48, 51, 63, 60};
    case HexFace::V0: return {0, 3, 51, 48};
    case HexFace::U1: return {3, 15, 63, 51};
    case HexFace::V1: return {15, 12, 60, 63};
    case HexFace::U0: return {12, 0, 48, 60};
  }
  return {0, 0, 0, 0};
}

namespace {

struct FaceKey {
  std::array<int, 4> n;
  bool operator==(const FaceKey& o) const { return n == o.n; }
};
struct FaceKeyHash {
  size_t operator()(const FaceKey& k) const {
    size_t h = static_cast<size_t>(1469598103934665603ull);  // truncated where size_t is 32-bit (WASM)
    for (int x : k.n) h = (h ^ static_cast<size_t>(static_cast<unsigned>(x))) * 1099511628211ull;
    return h;
  }
};

std::string where(const HexModel& m, const HexElement& e, int f) {
  const auto& me = m.macroElements[e.macroElement - 1];
  return "element " + std::to_string(e.id) + " (" + me.name + " [" + std::to_string(e.index[0]) + "," +
         std::to_string(e.index[1]) + "," + std::to_string(e.index[2]) + "]) face " + std::to_string(f);
}

}  // namespace

Result<AdjacencyReport> connectElements(HexModel& model) {
  std::unordered_map<FaceKey, std::pair<int, int>, FaceKeyHash> owner;  // key -> (element index, face)
  owner.reserve(model.elements.size() * 4);
  for (auto& e : model.elements) {
    e.neighbours.fill(0);
    e.faces.fill(FaceKind::Border);
  }
  for (int i = 0; i < static_cast<int>(model.elements.size()); ++i) {
    HexElement& e = model.elements[i];
    for (int f = 0; f < 6; ++f) {
      FaceKey key;
      const auto corners = hexFaceCorners(static_cast<HexFace>(f));
      for (int c = 0; c < 4; ++c) key.n[c] = e.nodes[corners[c]];
      std::sort(key.n.begin(), key.n.end());
      auto [it, inserted] = owner.emplace(key, std::make_pair(i, f));
      if (inserted) continue;
      const int j = it->second.first, g = it->second.second;
      if (j < 0) return Result<AdjacencyReport>::fail(where(model, e, f) + ": a face shared by three elements");
      HexElement& o = model.elements[j];
      e.neighbours[f] = o.id;
      o.neighbours[g] = e.id;
      e.faces[f] = o.faces[g] = FaceKind::Interior;
      it->second.first = -1;
    }
  }
  AdjacencyReport r;
  for (const auto& e : model.elements) {
    const auto& me = model.macroElements[e.macroElement - 1];
    for (int f = 0; f < 6; ++f) {
      if (e.faces[f] == FaceKind::Interior) {
        ++r.interiorFaces;
        if ((f == 0 && e.index[2] == 0) || (f == 1 && e.index[2] == me.elements[2] - 1))
          return Result<AdjacencyReport>::fail(where(model, e, f) + ": a surface face shared with element " +
                                               std::to_string(e.neighbours[f]));
        continue;
      }
      const bool onSide = (f == 2 && e.index[1] == 0) || (f == 3 && e.index[0] == me.elements[0] - 1) ||
                          (f == 4 && e.index[1] == me.elements[1] - 1) || (f == 5 && e.index[0] == 0);
      if (f == 0 && e.index[2] == 0) {
        model.elements[e.id - 1].faces[f] = FaceKind::White, ++r.whiteFaces;
      } else if (f == 1 && e.index[2] == me.elements[2] - 1) {
        model.elements[e.id - 1].faces[f] = FaceKind::Pial, ++r.pialFaces;
      } else if (onSide) {
        const int side = f - 2;
        if (me.neighbours[side] != 0)
          return Result<AdjacencyReport>::fail(where(model, e, f) + ": not shared with macro element " +
                                               std::to_string(me.neighbours[side]) + " across side " +
                                               std::to_string(side) + " (its nodes differ)");
        ++r.borderFaces;
      } else {
        return Result<AdjacencyReport>::fail(where(model, e, f) + ": an inner face of its macro element with no neighbour");
      }
    }
  }
  r.interiorFaces /= 2;
  return r;
}

std::vector<int> elementRings(const HexModel& model, int element, int rings) {
  const int n = static_cast<int>(model.elements.size());
  if (element < 1 || element > n) return {};
  std::vector<char> seen(static_cast<size_t>(n) + 1, 0);
  std::vector<int> all = {element}, front = {element};
  seen[element] = 1;
  for (int ring = 0; ring < rings && !front.empty(); ++ring) {
    std::vector<int> next;
    for (int id : front)
      for (int nb : model.elements[id - 1].neighbours)
        if (nb >= 1 && nb <= n && !seen[nb]) {
          seen[nb] = 1;
          next.push_back(nb);
        }
    all.insert(all.end(), next.begin(), next.end());
    front = std::move(next);
  }
  std::sort(all.begin(), all.end());
  return all;
}

}  // namespace bf
