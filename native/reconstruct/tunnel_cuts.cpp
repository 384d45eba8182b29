// Pass 5 of the reconstruction from contours, with cutTunnels: a genus-0
// object's region graph (region_graph.h) has no cycle, so the weakest link of
// each is left out of its prism slab; a maximum spanning forest (Kruskal 1956).
#include "reconstruct/reconstruction_passes.h"

#include <algorithm>
#include <tuple>
#include <utility>

#include "core/parallel.h"
#include "core/union_find.h"
#include "reconstruct/region_graph.h"

namespace bf {

// Tunnel cuts (prism_slab.h, OverlapLink).  With cutTunnels the object has
// genus 0, so a cycle of the graph whose nodes are the sections' regions
// and whose links are the slabs' connections between them is a tunnel, and
// one of its links is not in the object: a thin oblique sulcus that the
// sections see as overlap.  Links are kept strongest first (largest
// overlap area; a maximum spanning forest, Kruskal) and a link that would
// close a cycle is dropped from its slab's middle layer.  A Delaunay
// slab's connections are fixed unless the prisms join the same regions,
// and, where a drop is wanted there, reproduce its lateral pieces exactly;
// a Delaunay slab whose fixed connections close a cycle becomes prisms;
// an overlap that is not a disk is fixed (dropping it would change the
// complement).  Each drop lowers the genus by one: the regions it joined
// stay joined through the forest.
int cutTunnels(SlabSet& set, const Progress& progress) {
  int cuts = 0;
  std::vector<SlabOutput>& slabs = set.slabs;
  const int n = static_cast<int>(set.sections.size());
  // Global region ids, per section per contour edge (prismSection's order).
  std::vector<std::vector<int>> edgeRegion(n);
  std::vector<int> regionBase(n + 1, 0);
  std::vector<std::vector<int>> firstEdge(n);  // per contour, its first edge
  for (int k = 0; k < n; ++k) {
    edgeRegion[k] = sectionRegions(set.prismSection(k));
    int count = 0;
    for (int& r : edgeRegion[k]) {
      count = std::max(count, r + 1);
      if (r >= 0) r += regionBase[k];
    }
    regionBase[k + 1] = regionBase[k] + count;
    int e = 0;
    for (const auto& c : set.sections[k].contours) {
      firstEdge[k].push_back(e);
      e += static_cast<int>(c.size());
    }
  }
  auto contourRegion = [&](int k, size_t c) { return edgeRegion[k][firstEdge[k][c]]; };
  const int regions = regionBase[n];
  // Per slab: its overlap links, and for a Delaunay slab the regions its
  // solid pieces group (per region of the two sections, a representative).
  std::vector<std::vector<OverlapLink>> links(n - 1);
  std::vector<char> droppable(n - 1, 0);
  std::vector<std::vector<int>> signatures(n - 1);
  parallelForDynamic(n - 1, [&](size_t slab) {
    const int k = static_cast<int>(slab);
    links[k] = overlapLinks(set.prismSection(k), set.prismSection(k + 1), edgeRegion[k], edgeRegion[k + 1]);
    if (slabs[k].prism) {
      droppable[k] = 1;
      return;
    }
    // The Delaunay slab's grouping: regions joined through its lateral pieces.
    signatures[k] = lateralSignature(set, slabs[k].faces, k, static_cast<int>(set.position.size()));
    const std::vector<int>& signature = signatures[k];
    if (signature.size() == 1 && signature[0] == -1) return;
    const int lo = regionBase[k], count = regionBase[k + 2] - lo;
    UnionFind delaunay(count), prism(count);
    std::vector<int> pieceRegion;
    size_t c = 0;
    for (int j : {k, k + 1})
      for (size_t i = 0; i < set.sections[j].contours.size(); ++i, ++c) {
        const int piece = signature[c], r = contourRegion(j, i) - lo;
        if (piece >= static_cast<int>(pieceRegion.size())) pieceRegion.resize(piece + 1, -1);
        if (pieceRegion[piece] < 0)
          pieceRegion[piece] = r;
        else
          delaunay.unite(r, pieceRegion[piece]);
      }
    for (const auto& l : links[k]) prism.unite(l.regionA - lo, l.regionB - lo);
    bool same = true;
    for (int a = 0; a < count && same; ++a)
      for (int b = a + 1; b < count && same; ++b)
        same = (delaunay.find(a) == delaunay.find(b)) == (prism.find(a) == prism.find(b));
    droppable[k] = same ? 2 : 0;  // 2: a Delaunay slab the prisms may replace
  });
  progress.report("tunnel cuts", 0.3);

  struct Link {
    double area;
    int slab, index;
  };
  std::vector<Link> order;
  for (int k = 0; k + 1 < n; ++k)
    for (size_t i = 0; i < links[k].size(); ++i) order.push_back({links[k][i].area, k, static_cast<int>(i)});
  std::sort(order.begin(), order.end(), [](const Link& a, const Link& b) {
    return std::tie(b.area, a.slab, a.index) < std::tie(a.area, b.slab, b.index);
  });
  // Kruskal, again whenever a Delaunay slab turns out not to be replaceable.
  std::vector<std::vector<Eigen::Vector2d>> drops;
  std::vector<char> forced(n - 1, 0);  // Delaunay slabs replaced by prisms: their joins closed a cycle
  for (;;) {
    bool again = false;
    for (int k = 0; k + 1 < n; ++k)
      if (forced[k]) droppable[k] = 4;
    UnionFind joined(regions);
    auto join = [&](int a, int b) { joined.unite(a, b); };
    for (int k = 0; k + 1 < n; ++k) {
      if (droppable[k]) {
        for (const auto& l : links[k])
          if (!l.disk) join(l.regionA, l.regionB);
        continue;
      }
      // Fixed: the Delaunay slab's own grouping.
      const std::vector<int>& signature = signatures[k];
      std::vector<int> pieceRegion;
      size_t c = 0;
      for (int j : {k, k + 1})
        for (size_t i = 0; i < set.sections[j].contours.size() && signature.size() > 1; ++i, ++c) {
          const int piece = signature[c], r = contourRegion(j, i);
          if (piece >= static_cast<int>(pieceRegion.size())) pieceRegion.resize(piece + 1, -1);
          if (pieceRegion[piece] < 0)
            pieceRegion[piece] = r;
          else if (r != pieceRegion[piece]) {
            // A cycle of fixed joins: this slab becomes prisms, whose joins may be cut.
            if (joined.find(r) == joined.find(pieceRegion[piece]) && !forced[k]) {
              forced[k] = 1;
              again = true;
            }
            join(r, pieceRegion[piece]);
          }
        }
    }
    drops.assign(n - 1, {});
    for (const Link& o : order) {
      const OverlapLink& l = links[o.slab][o.index];
      if (!droppable[o.slab] || !l.disk) continue;
      if (!joined.unite(l.regionA, l.regionB)) drops[o.slab].push_back(l.inside);
    }
    if (again) continue;
    // A Delaunay slab with drops: the plain prisms must have its lateral pieces.
    for (int k = 0; k + 1 < n; ++k) {
      if (droppable[k] != 2 || drops[k].empty()) continue;
      constexpr int kLocal = 1 << 30;
      auto plain = prismSlab(set.prismSection(k), set.prismSection(k + 1), kLocal);
      if (plain && lateralSignature(set, plain->faces, k, kLocal) ==
                       lateralSignature(set, slabs[k].faces, k, kLocal)) {
        droppable[k] = 3;  // checked
      } else {
        droppable[k] = 0;
        again = true;
      }
    }
    if (!again) break;
  }
  progress.report("tunnel cuts", 0.6);

  // The slabs with drops, rebuilt on every core, joined in slab order.
  constexpr int kLocal = 1 << 30;
  std::vector<int> wanted;
  for (int k = 0; k + 1 < n; ++k)
    if (!drops[k].empty() || forced[k]) wanted.push_back(k);
  std::vector<Result<PrismSlab>> rebuilt(wanted.size(), Result<PrismSlab>::fail("no cut"));
  parallelForDynamic(wanted.size(), [&](size_t i) {
    const int k = wanted[i];
    rebuilt[i] = prismSlab(set.prismSection(k), set.prismSection(k + 1), kLocal, nullptr, 0.05, &drops[k]);
  });
  for (size_t i = 0; i < wanted.size(); ++i) {
    const int k = wanted[i];
    if (!rebuilt[i] || (rebuilt[i]->cuts == 0 && !forced[k]))
      continue;  // the checks failed: the slab keeps its links
    if (!slabs[k].prism) ++set.converted;
    set.install(k, *rebuilt[i], kLocal);
    set.drops[k] = std::move(drops[k]);
    cuts += rebuilt[i]->cuts;
  }
  progress.report("tunnel cuts", 1.0);
  return cuts;
}

}  // namespace bf
