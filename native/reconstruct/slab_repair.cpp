// Pass 3: the local repair of a Delaunay slab (see slab_repair.h;
// Boissonnat & Geiger 1993 on non-solid connections).
#include "reconstruct/slab_repair.h"

#include <algorithm>
#include <iterator>
#include <limits>
#include <set>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "core/edge_key.h"

namespace bf {
namespace delaunay_slab {

int vertexDefects(const Dt3& dt, Dt3::Vertex_handle v, const SlabVertices& ids,
                  std::vector<Dt3::Cell_handle>& cells) {
  cells.clear();
  dt.finite_incident_cells(v, std::back_inserter(cells));
  const int gv = v->info();
  const int sv = ids.side(gv);
  // Small flat arrays, sorted, instead of hash maps: a vertex's star has a
  // few dozen faces, and this runs for every vertex of every slab.
  thread_local std::vector<std::pair<int, int>> edgeFaces;  // (other vertex, faces)
  thread_local std::vector<std::pair<int, int>> next;       // link: a -> b for face (v, a, b)
  thread_local std::vector<int> ends;
  edgeFaces.clear();
  next.clear();
  ends.clear();
  int defects = 0;
  for (auto c : cells) {
    if (!(c->info() & kKept)) continue;
    const int iv = c->index(v);
    for (int i = 0; i < 4; ++i) {
      if (i == iv) continue;
      auto nb = c->neighbor(i);
      if (!dt.is_infinite(nb) && (nb->info() & kKept)) continue;
      // The facet facing away from vertex i: finite cells are positively
      // oriented, and vertex_triple_index(i, .) sees vertex i on its positive side.
      int g[3] = {c->vertex(Dt3::vertex_triple_index(i, 0))->info(),
                  c->vertex(Dt3::vertex_triple_index(i, 2))->info(),
                  c->vertex(Dt3::vertex_triple_index(i, 1))->info()};
      if (ids.side(g[0]) >= 0 && ids.side(g[0]) == ids.side(g[1]) && ids.side(g[1]) == ids.side(g[2]))
        continue;
      // Rotate so that v comes first: the link edge is (g[1], g[2]).
      while (g[0] != gv) std::rotate(g, g + 1, g + 3);
      ends.push_back(g[1]);
      ends.push_back(g[2]);
      next.emplace_back(g[1], g[2]);
    }
  }
  const SectionMesh* plane = ids.plane(sv);
  std::sort(ends.begin(), ends.end());
  for (size_t i = 0; i < ends.size();) {
    size_t j = i;
    while (j < ends.size() && ends[j] == ends[i]) ++j;
    edgeFaces.emplace_back(ends[i], static_cast<int>(j - i));
    i = j;
  }
  // Contour edges at v must each carry one face even when no face touches v.
  if (plane) {
    const int local = gv - ids.base(sv);
    for (int w : {plane->prevPoint[local], plane->nextPoint[local]}) {
      const int gw = ids.base(sv) + w;
      auto at = std::lower_bound(edgeFaces.begin(), edgeFaces.end(), std::make_pair(gw, 0));
      if (at == edgeFaces.end() || at->first != gw) edgeFaces.insert(at, {gw, 0});
    }
  }
  for (const auto& [w, count] : edgeFaces) {
    const bool inPlane = plane && ids.side(w) == sv;
    if (!inPlane) {
      if (count != 0 && count != 2) ++defects;
    } else {
      const bool contour = plane->contourEdges.count(edgeKey(gv - ids.base(sv), w - ids.base(sv))) > 0;
      if (count != (contour ? 1 : 0)) ++defects;
    }
  }
  if (next.empty()) return defects;
  // A link vertex with two outgoing edges is a defect (the first one kept).
  std::stable_sort(next.begin(), next.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  size_t kept = 0;
  for (size_t i = 0; i < next.size(); ++i) {
    if (kept > 0 && next[kept - 1].first == next[i].first) {
      ++defects;
      continue;
    }
    next[kept++] = next[i];
  }
  next.resize(kept);
  // One path or one cycle.
  ends.clear();
  for (const auto& [a, b] : next) ends.push_back(b);
  std::sort(ends.begin(), ends.end());
  int start = -1, starts = 0;
  for (const auto& [a, b] : next)
    if (!std::binary_search(ends.begin(), ends.end(), a)) start = a, ++starts;
  if (plane ? starts != 1 : starts != 0) return defects + 1;
  if (start < 0) start = next.front().first;
  size_t steps = 0;
  for (int cur = start; steps <= next.size();) {
    auto it =
        std::lower_bound(next.begin(), next.end(), std::make_pair(cur, std::numeric_limits<int>::min()));
    if (it == next.end() || it->first != cur) break;
    cur = it->second;
    ++steps;
    if (cur == start) break;
  }
  return defects + (steps == next.size() ? 0 : 1);
}

// Non-solid connections (Boissonnat's "non-solid" tetrahedra joined to the
// rest by an edge or a vertex) and other local defects: toggle the cells
// decided by a heuristic rule around each defective vertex, keeping a
// toggle when it lowers the defects of the vertices it touches.  Cells
// forced by a section's inside/outside are never changed, so containment
// is untouched.
// `remaining` receives the vertices still defective.  Only the first pass
// looks at every vertex; later ones at the defective and the touched.
int repairSlab(Dt3& dt, const SlabVertices& ids, std::vector<Dt3::Vertex_handle>& remaining) {
  int toggled = 0;
  std::vector<Dt3::Cell_handle> cells, scratch, ring;
  std::vector<Dt3::Edge> edges;
  std::vector<Dt3::Vertex_handle> candidates, bad;
  std::unordered_set<Dt3::Vertex_handle> touched;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) candidates.push_back(v);
  auto touch = [&](Dt3::Cell_handle c) {
    for (int q = 0; q < 4; ++q)
      if (!dt.is_infinite(c->vertex(q))) touched.insert(c->vertex(q));
  };
  for (int pass = 0;; ++pass) {
    bad.clear();
    for (auto v : candidates)
      if (vertexDefects(dt, v, ids, scratch) > 0) bad.push_back(v);
    if (bad.empty() || pass == 8) break;
    touched.clear();
    bool changed = false;
    for (auto v : bad) {
      if (vertexDefects(dt, v, ids, scratch) == 0) continue;
      cells.clear();
      dt.finite_incident_cells(v, std::back_inserter(cells));
      auto around = [&](Dt3::Cell_handle c) {
        int sum = 0;
        for (int i = 0; i < 4; ++i) sum += vertexDefects(dt, c->vertex(i), ids, scratch);
        return sum;
      };
      for (auto c : cells) {
        if (!(c->info() & kSoft)) continue;
        const int before = around(c);
        if (before == 0) continue;
        c->info() ^= kKept;
        if (around(c) < before) {
          ++toggled;
          changed = true;
          touch(c);
        } else {
          c->info() ^= kKept;
        }
      }
      if (vertexDefects(dt, v, ids, scratch) == 0) continue;
      // Two sheets meeting along an edge: around the edge the cells run
      // kept / removed / kept / removed; flipping one whole run (a wedge of
      // several cells) joins them, which no single flip does.
      edges.clear();
      dt.finite_incident_edges(v, std::back_inserter(edges));
      for (const auto& e : edges) {
        auto circ = dt.incident_cells(e), done = circ;
        ring.clear();
        do ring.push_back(circ);
        while (++circ != done);
        const size_t n = ring.size();
        auto kept = [&](size_t i) { return !dt.is_infinite(ring[i % n]) && (ring[i % n]->info() & kKept); };
        size_t first = 0;
        while (first < n && kept(first) == kept(first + n - 1)) ++first;
        if (first == n) continue;  // all one state: nothing to join
        for (size_t i = first; i < first + n;) {
          size_t j = i;
          while (j < first + n && kept(j) == kept(i)) ++j;
          bool soft = true;
          for (size_t m = i; m < j; ++m)
            if (dt.is_infinite(ring[m % n]) || !(ring[m % n]->info() & kSoft)) soft = false;
          if (soft) {
            std::unordered_set<Dt3::Vertex_handle> touched;
            for (size_t m = i; m < j; ++m)
              for (int q = 0; q < 4; ++q) touched.insert(ring[m % n]->vertex(q));
            auto sum = [&]() {
              int total = 0;
              for (auto w : touched) total += vertexDefects(dt, w, ids, scratch);
              return total;
            };
            const int before = sum();
            for (size_t m = i; m < j; ++m) ring[m % n]->info() ^= kKept;
            if (sum() < before) {
              toggled += static_cast<int>(j - i);
              changed = true;
              for (size_t m = i; m < j; ++m) touch(ring[m % n]);
              break;  // the ring changed: the next edge
            }
            for (size_t m = i; m < j; ++m) ring[m % n]->info() ^= kKept;
          }
          i = j;
        }
      }
    }
    if (!changed) break;
    candidates = bad;
    for (auto v : touched) candidates.push_back(v);
    // By id, not by handle address: the order decides which flips win.
    std::sort(candidates.begin(), candidates.end(),
              [](Dt3::Vertex_handle a, Dt3::Vertex_handle b) { return a->info() < b->info(); });
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  }
  remaining = bad;
  return toggled;
}

// Saddles and ears the greedy flips cannot open: each flip alone makes
// things worse, only several together help.  Around a vertex still
// defective, remove connected groups (face-adjacent, up to kMaxGroup) of its
// kept heuristic cells together, keeping a group removal when it lowers the defects
// of the vertices those cells touch (a cell's state changes the defects of
// its four vertices only, so the comparison is exact and every kept flip
// strictly lowers the total: it terminates).  Forced cells stay as they are.
int repairClusters(Dt3& dt, const SlabVertices& ids, std::vector<Dt3::Vertex_handle>& remaining) {
  constexpr size_t kMaxGroup = 8;
  int toggled = 0;
  // By id: the order of the vertices decides which flips win.
  std::sort(remaining.begin(), remaining.end(),
            [](Dt3::Vertex_handle a, Dt3::Vertex_handle b) { return a->info() < b->info(); });
  std::vector<Dt3::Cell_handle> cells, soft, scratch;
  std::vector<Dt3::Vertex_handle> still, around;
  for (auto v : remaining) {
    for (int iteration = 0; iteration < 16 && vertexDefects(dt, v, ids, scratch) > 0; ++iteration) {
      cells.clear();
      dt.finite_incident_cells(v, std::back_inserter(cells));
      soft.clear();
      for (auto c : cells)
        if (c->info() & kSoft) soft.push_back(c);
      std::unordered_map<Dt3::Cell_handle, int> index;
      for (size_t i = 0; i < soft.size(); ++i) index.emplace(soft[i], static_cast<int>(i));
      std::vector<std::vector<int>> adjacent(soft.size());
      for (size_t i = 0; i < soft.size(); ++i)
        for (int f = 0; f < 4; ++f)
          if (auto it = index.find(soft[i]->neighbor(f)); it != index.end())
            adjacent[i].push_back(it->second);
      // Connected groups, each once (sorted index lists).
      std::set<std::vector<int>> groups;
      std::vector<std::vector<int>> frontier;
      for (size_t i = 0; i < soft.size(); ++i) frontier.push_back({static_cast<int>(i)});
      for (size_t size = 1; size <= kMaxGroup && !frontier.empty(); ++size) {
        std::vector<std::vector<int>> grown;
        for (const auto& g : frontier) {
          if (!groups.insert(g).second) continue;
          if (size == kMaxGroup) continue;
          for (int i : g)
            for (int j : adjacent[i]) {
              if (std::find(g.begin(), g.end(), j) != g.end()) continue;
              auto h = g;
              h.insert(std::lower_bound(h.begin(), h.end(), j), j);
              if (!groups.count(h)) grown.push_back(std::move(h));
            }
        }
        frontier = std::move(grown);
      }
      bool improved = false;
      for (const auto& g : groups) {
        around.clear();
        for (int i : g)
          for (int q = 0; q < 4; ++q)
            if (!dt.is_infinite(soft[i]->vertex(q))) around.push_back(soft[i]->vertex(q));
        std::sort(around.begin(), around.end());
        around.erase(std::unique(around.begin(), around.end()), around.end());
        auto sum = [&]() {
          int total = 0;
          for (auto w : around) total += vertexDefects(dt, w, ids, scratch);
          return total;
        };
        // Only removals: adding cells here can bridge two objects (the
        // fewest defects do not see components), removing cannot.
        bool allKept = true;
        for (int i : g)
          if (!(soft[i]->info() & kKept)) allKept = false;
        if (!allKept) continue;
        const int before = sum();
        for (int i : g) soft[i]->info() ^= kKept;
        if (sum() < before) {
          toggled += static_cast<int>(g.size());
          improved = true;
          break;
        }
        for (int i : g) soft[i]->info() ^= kKept;
      }
      if (!improved) break;
    }
    if (vertexDefects(dt, v, ids, scratch) > 0) still.push_back(v);
  }
  remaining = still;
  return toggled;
}

}  // namespace delaunay_slab
}  // namespace bf
