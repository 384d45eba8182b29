// Pass 6 of the reconstruction from contours, with cutTunnels: the dual of the
// tunnel cuts.  A genus-0 surface bounds as many loops outside as inside
// (Alexander duality), so the complement's region graph must be acyclic too;
// and a Delaunay slab that caps an island is replaced where prisms join it.
#include "reconstruct/reconstruction_passes.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <utility>

#include "core/edge_key.h"
#include "core/parallel.h"
#include "core/union_find.h"
#include "reconstruct/region_graph.h"

namespace bf {

using section_triangulation::Dt2;

// Loops of the complement (the dual of the tunnel cuts).  A closed surface
// has as many tunnels through its inside as around it, so a genus-0 object
// also leaves the graph of the complement's pieces acyclic: nodes are the
// complement's regions of each section (the unbounded one and each hole),
// and each slab's complement pieces join the regions they touch.  A
// Delaunay slab can join a section's hole to a neighbouring gap the next
// section does not have there (a hole that ends as a pit, whose column the
// tetrahedra open sideways into a nearby sulcus); when that closes a cycle
// with the other slabs' joins, the slab becomes prisms, which join holes
// only through their overlap, provided the prisms group the solid's regions
// the same way (the tunnel cuts' forest stands) and the cycle rank of the
// complement graph falls without a component more (no new cavity).
ComplementLoopCounts closeComplementLoops(SlabSet& set, const Progress& progress, ComplementGraph* out) {
  ComplementLoopCounts counts;
  std::vector<SlabOutput>& slabs = set.slabs;
  const int n = static_cast<int>(set.sections.size());
  // Per section, per contour: the plane region (face component) inside and outside it.
  std::vector<int> regionBase(n + 1, 0);
  std::vector<std::vector<int>> insideOf(n), outsideOf(n);
  for (int k = 0; k < n; ++k) {
    const SectionMesh& S = set.sections[k];
    regionBase[k + 1] = regionBase[k] + static_cast<int>(S.componentInside.size());
    if (S.empty()) continue;
    std::unordered_map<std::uint64_t, std::pair<int, int>> side;  // contour edge -> (inside, outside)
    for (auto f = S.dt->all_faces_begin(); f != S.dt->all_faces_end(); ++f)
      for (int i = 0; i < 3; ++i) {
        auto va = f->vertex(Dt2::cw(i)), vb = f->vertex(Dt2::ccw(i));
        if (S.dt->is_infinite(va) || S.dt->is_infinite(vb)) continue;
        const std::uint64_t e = edgeKey(va->info(), vb->info());
        if (!S.contourEdges.count(e)) continue;
        const int comp = S.dt->is_infinite(f) ? 0 : f->info();
        auto& s = side.emplace(e, std::make_pair(-1, -1)).first->second;
        (S.componentInside[comp] ? s.first : s.second) = regionBase[k] + comp;
      }
    for (const auto& c : S.contours) {
      const auto it = side.find(edgeKey(c[0], c[1]));
      // Contour edges are edges of the conforming triangulation (buildSection): never otherwise.
      if (it == side.end() || it->second.first < 0 || it->second.second < 0) return counts;
      insideOf[k].push_back(it->second.first);
      outsideOf[k].push_back(it->second.second);
    }
  }
  const int below = regionBase[n], above = below + 1, nodes = above + 1;
  // A slab's joins, from its lateral pieces: per piece, the regions on
  // either side of the contours it bounds.  Empty for a slab with a closed
  // piece (its checks failed; the guarantees will say so).
  struct Joins {
    std::vector<std::pair<int, int>> solid, complement;
  };
  auto joinsOf = [&](const std::vector<std::array<int, 3>>& faces, int k, int firstNew) {
    Joins j;
    const std::vector<int> signature = lateralSignature(set, faces, k, firstNew);
    if (signature.size() == 1 && signature[0] == -1) return j;
    // The slab's pieces on each side join the regions their lateral pieces
    // meet (several lateral pieces can bound one slab piece: its outline
    // and the walls of its holes); a local union-find keeps one join per
    // region a piece adds, so that only cycles between slabs are counted.
    const int lo = regionBase[k], count = regionBase[k + 2] - lo;
    auto local = [&](int region) {
      return region == below ? count : region == above ? count + 1 : region - lo;
    };
    auto global = [&](int i) { return i == count ? below : i == count + 1 ? above : lo + i; };
    UnionFind solidJoined(count + 2), complementJoined(count + 2);
    std::vector<int> solidOf, complementOf;
    size_t c = 0;
    for (int s : {k, k + 1})
      for (size_t i = 0; i < set.sections[s].contours.size(); ++i, ++c) {
        const int piece = signature[c];
        if (piece >= static_cast<int>(solidOf.size())) {
          solidOf.resize(piece + 1, -1);
          complementOf.resize(piece + 1, -1);
        }
        // The end sections' complement regions open onto the half-spaces beyond.
        const int in = local(insideOf[s][i]), out = local(s == 0       ? below
                                                          : s == n - 1 ? above
                                                                       : outsideOf[s][i]);
        if (solidOf[piece] < 0) {
          solidOf[piece] = in;
          complementOf[piece] = out;
          continue;
        }
        if (solidJoined.unite(in, solidOf[piece])) j.solid.emplace_back(global(in), global(solidOf[piece]));
        if (complementJoined.unite(out, complementOf[piece]))
          j.complement.emplace_back(global(out), global(complementOf[piece]));
      }
    return j;
  };
  std::vector<Joins> joins(n - 1);
  parallelForDynamic(n - 1, [&](size_t k) {
    joins[k] = joinsOf(slabs[k].faces, static_cast<int>(k), static_cast<int>(set.position.size()));
  });
  // Components and cycle rank of the complement's (or the solid's) graph.
  auto graph = [&](const std::vector<Joins>& all, bool solid = false) {
    UnionFind joined(nodes);
    long long rank = 0;
    int components = nodes;
    for (const auto& j : all)
      for (const auto& [a, b] : solid ? j.solid : j.complement) {
        if (joined.unite(a, b))
          --components;
        else
          ++rank;
      }
    return std::make_pair(components, rank);
  };
  auto [components, rank] = graph(joins);
  // Same partition of the two sections' solid regions?
  auto sameSolid = [&](int k, const Joins& x, const Joins& y) {
    const int lo = regionBase[k], count = regionBase[k + 2] - lo;
    UnionFind ux(count), uy(count);
    for (const auto& [a, b] : x.solid) ux.unite(a - lo, b - lo);
    for (const auto& [a, b] : y.solid) uy.unite(a - lo, b - lo);
    std::vector<int> toY(count, -1), toX(count, -1);  // a bijection between the classes
    for (int i = 0; i < count; ++i) {
      const int rx = ux.find(i), ry = uy.find(i);
      if (toY[rx] < 0 && toX[ry] < 0) {
        toY[rx] = ry;
        toX[ry] = rx;
      } else if (toY[rx] != ry || toX[ry] != rx) {
        return false;
      }
    }
    return true;
  };
  // The Delaunay slabs whose joins close a cycle after every prism slab's
  // and the Delaunay slabs' before them.
  UnionFind joinedBefore(nodes);
  std::vector<int> suspects;
  for (int pass : {0, 1})
    for (int k = 0; k + 1 < n; ++k) {
      if (slabs[k].prism != (pass == 0)) continue;
      bool closes = false;
      for (const auto& [a, b] : joins[k].complement)
        if (!joinedBefore.unite(a, b)) closes = true;
      if (closes && pass == 1) suspects.push_back(k);
    }
  constexpr int kLocal = 1 << 30;
  for (size_t i = 0; i < suspects.size(); ++i) {
    const int k = suspects[i];
    auto prism = prismSlab(set.prismSection(k), set.prismSection(k + 1), kLocal);
    if (!prism) continue;
    Joins candidate = joinsOf(prism->faces, k, kLocal);
    if (!sameSolid(k, joins[k], candidate)) continue;
    std::swap(joins[k], candidate);
    const auto [c, r] = graph(joins);
    if (r < rank && c <= components) {
      set.install(k, *prism, kLocal);
      ++set.converted;
      ++counts.replaced;
      rank = r;
      components = c;
    } else {
      std::swap(joins[k], candidate);
    }
    progress.report("complement loops", (i + 1.0) / suspects.size());
  }

  // Islands: a piece of the solid the Delaunay slabs capped on both sides
  // (a blob in one section whose neighbours overlap it only slightly).
  // A Delaunay slab at a region outside the solid graph's largest
  // component becomes prisms where they join it through the overlap: the
  // solid's components fall, neither graph gains a cycle and the
  // complement's components stay.
  auto [solidComponents, solidRank] = graph(joins, true);
  UnionFind solidJoined(nodes);
  for (const auto& j : joins)
    for (const auto& [a, b] : j.solid) solidJoined.unite(a, b);
  // The main component has the most contours; of equal ones, the one with the smallest region.
  std::vector<int> size(nodes, 0), smallest(nodes, -1);
  for (int r = 0; r < nodes; ++r) {
    int& s = smallest[solidJoined.find(r)];
    if (s < 0) s = r;
  }
  for (int k = 0; k < n; ++k)
    for (int r : insideOf[k]) ++size[solidJoined.find(r)];
  int main = solidJoined.find(0);
  for (int r = 0; r < nodes; ++r)
    if (size[r] > size[main] || (size[r] == size[main] && size[r] > 0 && smallest[r] < smallest[main]))
      main = r;

  std::vector<int> islandSlabs;
  // Per contour edge, the region inside it (overlapLinks' labels).
  auto edgeRegions = [&](int s) {
    std::vector<int> labels;
    for (size_t i = 0; i < set.sections[s].contours.size(); ++i)
      labels.insert(labels.end(), set.sections[s].contours[i].size(), insideOf[s][i]);
    return labels;
  };
  for (int k = 0; k + 1 < n; ++k) {
    if (slabs[k].prism) continue;
    bool island = false;
    for (int s : {k, k + 1})
      for (int r : insideOf[s]) island = island || solidJoined.find(r) != main;
    if (!island) continue;
    // Only where the prisms would join two of the solid's components (the
    // overlap, from the contours' arrangement alone, is cheap).
    bool joins = false;
    for (const auto& l :
         overlapLinks(set.prismSection(k), set.prismSection(k + 1), edgeRegions(k), edgeRegions(k + 1)))
      joins = joins || solidJoined.find(l.regionA) != solidJoined.find(l.regionB);
    if (joins) islandSlabs.push_back(k);
  }
  for (const int k : islandSlabs) {
    auto prism = prismSlab(set.prismSection(k), set.prismSection(k + 1), kLocal);
    if (!prism) continue;
    Joins candidate = joinsOf(prism->faces, k, kLocal);
    std::swap(joins[k], candidate);
    const auto [c, r] = graph(joins);
    const auto [sc, sr] = graph(joins, true);
    if (sc < solidComponents && sr <= solidRank && c == components && r <= rank) {
      set.install(k, *prism, kLocal);
      ++set.converted;
      ++counts.islands;
      solidComponents = sc;
      solidRank = sr;
      rank = r;
    } else {
      std::swap(joins[k], candidate);
    }
  }
  if (out) {
    out->known = true;
    out->nodes = nodes;
    out->below = below;
    out->above = above;
    out->outsideOf = outsideOf;
    out->exterior.resize(n);
    for (int k = 0; k < n; ++k) out->exterior[k] = k == 0 ? below : k == n - 1 ? above : regionBase[k];
    out->joins.resize(n - 1);
    for (int k = 0; k + 1 < n; ++k) out->joins[k] = joins[k].complement;
  }
  return counts;
}

}  // namespace bf
