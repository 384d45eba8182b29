// Pass 6b of the reconstruction from contours, with cutTunnels: loops of the
// complement through prism slabs, each closed by a lid over a section's hole.
// Alexander duality: the complement of a genus-0 solid in the 3-sphere is
// genus 0 too, so the graph of the complement's pieces (nodes: each
// section's complement regions, the unbounded one and each hole; links: each
// slab's complement pieces joining them) has no cycle; a maximum spanning
// forest (Kruskal 1956, largest overlap first) keeps the likelier joins.
#include <algorithm>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/parallel.h"
#include "core/union_find.h"
#include "reconstruct/reconstruction_passes.h"
#include "reconstruct/region_graph.h"

namespace bf {

namespace {

// A union-find over the few regions one slab touches, by node id.
struct LocalSets {
  std::unordered_map<int, int> parent;
  int find(int a) {
    auto it = parent.find(a);
    if (it == parent.end()) return a;
    const int root = find(it->second);
    parent[a] = root;
    return root;
  }
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent[std::max(a, b)] = std::min(a, b);
    return true;
  }
};

}  // namespace

// Complement caps.  A section's hole whose column the prisms open into the
// complement of the neighbouring section on both sides (where those sections
// have no material over it) makes the ring of solid around the hole a
// handle: the complement runs outside -> slab k-1 -> hole -> slab k ->
// outside.  A genus-0 object cannot have it: its real hole is a pit, capped
// on one side between the sections.  complement_loops.cpp closes such loops
// where a Delaunay slab opens them; a prism slab joins the complement
// exactly through the overlaps of complement regions at mid-height, so
// there the hole is cut off from the slab by giving the middle layer solid
// material over each of its overlaps with the other section's complement
// (the dual of a tunnel cut's drop, carried in the same list: prism_slab.h),
// a lid at mid-height joined to the ring around the hole.
//
// A Delaunay slab at a hole takes part where its complement pieces join the
// regions as the overlaps do (complement_loops.cpp replaces the others
// where that lowers the cycle rank): a cap there makes it prisms, kept only
// when the plain prisms have its lateral pieces (as a tunnel cut's are).
//
// The unit of a cut is a hole in one slab (all its overlaps there: two
// overlaps with the same region are one piece of the slab's complement, a
// loop inside one slab that is not the graph's).  The joins of the other
// Delaunay slabs, of overlaps between unbounded regions and of holes with an
// overlap that is not a disk are fixed and taken first; the holes' joins then
// largest total overlap first, so each cycle loses its smallest (the likelier
// cap).  A cap that fails its slab's checks (prismSlab: pieces kept, the
// Euler characteristic up by one per overlap capped, a manifold) is left out,
// and the forest is chosen again without it, a few times.
int capComplementLoops(SlabSet& set, const ComplementGraph& graph, const Progress& progress) {
  if (!graph.known) return 0;
  const int n = set.sectionCount();
  std::vector<SlabOutput>& slabs = set.slabs;
  // Per section, per contour edge (prismSection's order): the complement node outside it.
  std::vector<std::vector<int>> edgeNode(n);
  for (int k = 0; k < n; ++k) {
    const auto& contours = set.sections[k].contours;
    if (graph.outsideOf[k].size() != contours.size()) return 0;
    for (size_t i = 0; i < contours.size(); ++i) {
      const int node = k == 0 ? graph.below : k == n - 1 ? graph.above : graph.outsideOf[k][i];
      edgeNode[k].insert(edgeNode[k].end(), contours[i].size(), node);
    }
  }
  auto isHole = [&](int k, int node) {
    return k > 0 && k < n - 1 && node != graph.exterior[k] && node != graph.below && node != graph.above;
  };
  std::vector<char> holed(n, 0);  // the section has a hole (a complement region other than the unbounded one)
  for (int k = 0; k < n; ++k)
    for (int node : edgeNode[k]) holed[k] = holed[k] || isHole(k, node);
  // The prism slabs' complement joins at a hole: the overlaps of complement
  // regions at mid-height.  Elsewhere (and in Delaunay slabs) the joins as
  // complement_loops read them from the slab's lateral pieces, all fixed.
  std::vector<std::vector<OverlapLink>> links(n - 1);
  parallelForDynamic(n - 1, [&](size_t slab) {
    const int k = static_cast<int>(slab);
    if (!(holed[k] || holed[k + 1])) return;
    links[k] = overlapLinks(set.prismSection(k), set.prismSection(k + 1), edgeNode[k], edgeNode[k + 1], true);
    if (slabs[k].prism) return;
    // A Delaunay slab takes part where its complement pieces join the
    // regions as the overlaps do (its tetrahedra open no hole sideways):
    // then capping one is converting it to prisms that keep its lateral
    // pieces, checked when it is rebuilt.
    LocalSets byLinks, byJoins;
    std::vector<int> nodes;
    for (const auto& l : links[k]) {
      byLinks.unite(l.regionA, l.regionB);
      nodes.push_back(l.regionA);
      nodes.push_back(l.regionB);
    }
    for (const auto& [a, b] : graph.joins[k]) {
      byJoins.unite(a, b);
      nodes.push_back(a);
      nodes.push_back(b);
    }
    bool same = true;
    for (size_t i = 0; i < nodes.size() && same; ++i)
      for (size_t j = i + 1; j < nodes.size() && same; ++j)
        same = (byLinks.find(nodes[i]) == byLinks.find(nodes[j])) == (byJoins.find(nodes[i]) == byJoins.find(nodes[j]));
    if (!same) links[k].clear();
  });
  progress.report("complement caps", 0.3);
  // The units: per prism slab, each hole of either section with its overlaps there.
  struct Unit {
    int slab = 0, hole = 0;
    std::vector<int> links;
    double area = 0.0;
    bool cuttable = true;
    char state = 0;  // 0: open, 1: capped, 2: rejected (fixed)
  };
  std::vector<Unit> units;
  std::vector<std::vector<int>> unitsOfLink(n - 1);  // per slab, per link: a unit index per hole end, -1 none
  for (int k = 0; k + 1 < n; ++k) {
    std::vector<std::pair<int, int>> holeUnit;  // hole node -> unit
    auto unitOf = [&](int hole) {
      for (const auto& [h, u] : holeUnit)
        if (h == hole) return u;
      units.push_back({k, hole, {}, 0.0, true, 0});
      holeUnit.emplace_back(hole, static_cast<int>(units.size()) - 1);
      return static_cast<int>(units.size()) - 1;
    };
    unitsOfLink[k].assign(2 * links[k].size(), -1);
    for (size_t i = 0; i < links[k].size(); ++i) {
      const OverlapLink& l = links[k][i];
      const int ends[2] = {isHole(k, l.regionA) ? l.regionA : -1, isHole(k + 1, l.regionB) ? l.regionB : -1};
      for (int e = 0; e < 2; ++e) {
        if (ends[e] < 0) continue;
        const int u = unitOf(ends[e]);
        units[u].links.push_back(static_cast<int>(i));
        units[u].area += l.area;
        units[u].cuttable = units[u].cuttable && l.disk;
        unitsOfLink[k][2 * i + e] = u;
      }
    }
  }
  std::vector<int> order(units.size());
  for (size_t u = 0; u < units.size(); ++u) order[u] = static_cast<int>(u);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return std::tie(units[b].area, units[a].slab, units[a].hole) < std::tie(units[a].area, units[b].slab, units[b].hole);
  });
  constexpr int kLocal = 1 << 30;
  std::vector<Result<PrismSlab>> built(n - 1, Result<PrismSlab>::fail("no cap"));
  std::vector<std::vector<Eigen::Vector2d>> points(n - 1);  // per slab: its drops, then its caps
  for (int k = 0; k + 1 < n; ++k) points[k] = set.drops[k];
  std::vector<int> caps(n - 1, 0), holes(n - 1, 0);  // per slab: overlaps capped, holes they cap
  for (int round = 0; round < 3; ++round) {
    // A link is gone when a unit at either end is capped; it is fixed unless an open unit holds it.
    auto gone = [&](int k, size_t i) {
      for (int e = 0; e < 2; ++e) {
        const int u = unitsOfLink[k][2 * i + e];
        if (u >= 0 && units[u].state == 1) return true;
      }
      return false;
    };
    auto open = [&](int u) { return u >= 0 && units[u].state == 0 && units[u].cuttable; };
    // Kruskal: the graph's joins as the slabs' pieces make them (a join
    // between regions one slab already joins is no cycle), fixed first.
    UnionFind joined(graph.nodes);
    std::vector<LocalSets> local(n - 1);  // per slab: the regions its pieces join so far
    auto join = [&](int k, int a, int b) {
      if (local[k].unite(a, b)) joined.unite(a, b);
    };
    for (int k = 0; k + 1 < n; ++k) {
      if (links[k].empty()) {
        for (const auto& [a, b] : graph.joins[k]) join(k, a, b);
        continue;
      }
      for (size_t i = 0; i < links[k].size(); ++i)
        if (!gone(k, i) && !open(unitsOfLink[k][2 * i]) && !open(unitsOfLink[k][2 * i + 1]))
          join(k, links[k][i].regionA, links[k][i].regionB);
    }
    std::vector<std::vector<int>> wanted(n - 1);
    std::vector<int> slabsWanted;
    for (int u : order) {
      if (!open(u)) continue;
      const Unit& unit = units[u];
      const int k = unit.slab;
      // The distinct pieces the hole joins in this slab, and whether two lie in one class already.
      std::vector<int> ends{unit.hole};
      for (int i : unit.links) {
        if (gone(k, i)) continue;
        const OverlapLink& l = links[k][i];
        ends.push_back(l.regionA == unit.hole ? l.regionB : l.regionA);
      }
      std::vector<int> pieces, classes;
      for (int e : ends) pieces.push_back(local[k].find(e));
      std::sort(pieces.begin(), pieces.end());
      pieces.erase(std::unique(pieces.begin(), pieces.end()), pieces.end());
      for (int p : pieces) classes.push_back(joined.find(p));
      std::sort(classes.begin(), classes.end());
      const bool cycle = std::adjacent_find(classes.begin(), classes.end()) != classes.end();
      if (!cycle) {
        for (size_t e = 1; e < ends.size(); ++e) join(k, ends[0], ends[e]);
        continue;
      }
      if (wanted[k].empty()) slabsWanted.push_back(k);
      wanted[k].push_back(u);
    }
    if (slabsWanted.empty()) break;
    std::sort(slabsWanted.begin(), slabsWanted.end());
    // Each slab's holes one at a time (one that fails must not cost the others), on every core.
    std::vector<char> anyRejected(n - 1, 0);
    parallelForDynamic(slabsWanted.size(), [&](size_t j) {
      const int k = slabsWanted[j];
      const int drops = static_cast<int>(set.drops[k].size());
      for (int u : wanted[k]) {
        std::vector<Eigen::Vector2d> trial = points[k];
        int more = 0;
        for (int i : units[u].links)
          if (!gone(k, i)) {
            trial.push_back(links[k][i].inside);
            ++more;
          }
        auto slab = prismSlab(set.prismSection(k), set.prismSection(k + 1), kLocal, nullptr, 0.05, &trial);
        bool keeps = true;  // a Delaunay slab: its plain prisms have its lateral pieces
        if (slab && !slabs[k].prism && caps[k] == 0) {
          auto plain = prismSlab(set.prismSection(k), set.prismSection(k + 1), kLocal);
          keeps = plain && lateralSignature(set, plain->faces, k, kLocal) == lateralSignature(set, slabs[k].faces, k, kLocal);
        }
        if (slab && keeps && slab->caps == caps[k] + more && slab->cuts == drops) {
          points[k] = std::move(trial);
          caps[k] += more;
          ++holes[k];
          units[u].state = 1;
          built[k] = std::move(slab);
        } else {
          units[u].state = 2;
          anyRejected[k] = 1;
        }
      }
    });
    progress.report("complement caps", 0.3 + 0.2 * (round + 1));
    if (std::find(anyRejected.begin(), anyRejected.end(), 1) == anyRejected.end()) break;
  }
  int total = 0;
  for (int k = 0; k + 1 < n; ++k) {
    if (caps[k] == 0 || !built[k]) continue;
    if (!slabs[k].prism) ++set.converted;
    set.install(k, *built[k], kLocal);
    set.drops[k] = std::move(points[k]);  // the sulcal channels rebuild the slab with its caps
    total += holes[k];
  }
  progress.report("complement caps", 1.0);
  return total;
}

}  // namespace bf
