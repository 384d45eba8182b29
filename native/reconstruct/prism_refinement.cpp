// The common refinement at mid-height (prism_refinement.h): the overlay of
// both sections' triangulations, a constrained Delaunay triangulation with
// intersecting constraints (CGAL's Constrained_triangulation_plus_2), with
// the channel and bridge strips as further constraints.  Which section
// triangle, strip or dropped overlap component a face belongs to is decided
// here once, combinatorially where it can be, so that every later pass reads
// membership instead of recomputing geometry.
#include "reconstruct/prism_refinement.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <unordered_set>
#include <vector>

#include "core/edge_key.h"

namespace bf::prism {

namespace {

// A complement cap (complement_caps.cpp): the component of the faces outside
// both sections that f lies in, and around it the faces of exactly one
// section that share a vertex with it, so that the lid sits on that
// section's solid (or under it) along a ring instead of touching it along an
// edge.  Where M would then meet a vertex in more than one fan (the ring
// reaching towards A n B), the faces of one section around that vertex
// join the ring too, a few times; the checks (cutValid) decide the rest.
void addCap(Refinement& r, CdtPlus::Face_handle f) {
  auto outside = [&](CdtPlus::Face_handle g) { return !r.cdt.is_infinite(g) && !r.inA(g) && !r.inB(g); };
  auto single = [&](CdtPlus::Face_handle g) { return !r.cdt.is_infinite(g) && r.inA(g) != r.inB(g); };
  std::vector<CdtPlus::Face_handle> lid{f}, stack{f};
  r.capped.insert(f);
  while (!stack.empty()) {
    auto g = stack.back();
    stack.pop_back();
    for (int e = 0; e < 3; ++e) {
      auto h = g->neighbor(e);
      if (!outside(h) || !r.capped.insert(h).second) continue;
      lid.push_back(h);
      stack.push_back(h);
    }
  }
  ++r.caps;
  std::vector<CdtPlus::Vertex_handle> around;
  for (auto g : lid)
    for (int i = 0; i < 3; ++i) around.push_back(g->vertex(i));
  for (int round = 0; round < 4 && !around.empty(); ++round) {
    std::vector<CdtPlus::Vertex_handle> next;
    for (auto v : around) {
      auto g = r.cdt.incident_faces(v), done = g;
      do {
        if (single(g) && r.capped.insert(g).second)
          for (int i = 0; i < 3; ++i) next.push_back(g->vertex(i));
      } while (++g != done);
    }
    // The ring's outer vertices where M meets in more than one fan.
    around.clear();
    for (auto v : next) {
      if (r.cdt.is_infinite(v)) continue;
      auto g = r.cdt.incident_faces(v), done = g;
      int changes = 0;
      do {
        auto h = g;
        ++h;
        const bool mg = !r.cdt.is_infinite(g) && r.inM(g), mh = !r.cdt.is_infinite(h) && r.inM(h);
        changes += mg != mh;
      } while (++g != done);
      if (changes > 2) around.push_back(v);
    }
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
  }
}

}  // namespace

bool buildRefinement(const PrismSection* const sections[2], const std::vector<Quad>& quads,
                     const std::vector<Quad>& bridges, Refinement& r,
                     const std::vector<Eigen::Vector2d>* drops) {
  // The sections' points first, each located from the one before (contour
  // order is spatially coherent), then their edges by vertex handles: no
  // point location per constraint.  The constrained Delaunay triangulation
  // does not depend on the order.
  for (int side = 0; side < 2; ++side) {
    const PrismSection* s = sections[side];
    const auto& P = *s->points;
    std::vector<CdtPlus::Vertex_handle> handle(P.size());
    std::vector<char> used(P.size(), 0);
    for (const auto& t : s->triangles)
      for (int a : t) used[a] = 1;
    CdtPlus::Face_handle hint;
    for (size_t a = 0; a < P.size(); ++a) {
      if (!used[a]) continue;
      handle[a] = r.cdt.insert(K::Point_2(P[a].x(), P[a].y()), hint);
      hint = handle[a]->face();
    }
    for (const auto& t : s->triangles)
      for (int i = 0; i < 3; ++i) {
        const int a = t[i], b = t[(i + 1) % 3];
        const int ga = s->base + a, gb = s->base + b;
        if (r.chains.count(edgeKey(ga, gb))) continue;
        auto id = r.cdt.insert_constraint(handle[a], handle[b]);
        r.chains.emplace(edgeKey(ga, gb), Refinement::Chain{id, ga});
      }
  }
  for (const auto* set : {&quads, &bridges})
    for (const Quad& q : *set)
      for (int i = 0; i < 4; ++i)
        r.cdt.insert_constraint(K::Point_2(q[i].x(), q[i].y()), K::Point_2(q[(i + 1) % 4].x(), q[(i + 1) % 4].y()));
  int id = 0;
  for (auto v = r.cdt.all_vertices_begin(); v != r.cdt.all_vertices_end(); ++v) v->info().id = id++;
  id = 0;
  for (auto f = r.cdt.all_faces_begin(); f != r.cdt.all_faces_end(); ++f) f->info().id = id++;
  if (r.cdt.number_of_faces() == 0) return true;
  // Which section triangle each refinement face lies in, combinatorially:
  // from the faces just inside each triangle's edges, flood across the
  // refinement's edges that are not pieces of that section's edges (a
  // point location of the face centroid can err on slivers along an edge).
  for (int side = 0; side < 2; ++side) {
    const PrismSection& s = *sections[side];
    std::unordered_set<std::uint64_t> pieces;  // sub-edges of this section's edges, as refinement indices
    std::vector<CdtPlus::Face_handle> queue;
    for (size_t ti = 0; ti < s.triangles.size(); ++ti) {
      std::array<int, 3> t = s.triangles[ti];
      const auto& P = *s.points;
      if (orient2d(P[t[0]], P[t[1]], P[t[2]]) < 0) std::swap(t[1], t[2]);
      for (int i = 0; i < 3; ++i) {
        const auto hs = r.chainHandles(s.base + t[i], s.base + t[(i + 1) % 3]);
        for (size_t j = 0; j + 1 < hs.size(); ++j) {
          pieces.insert(edgeKey(r.idx(hs[j]), r.idx(hs[j + 1])));
          CdtPlus::Face_handle f;
          int e;
          if (!r.cdt.is_edge(hs[j], hs[j + 1], f, e)) continue;
          // The face to the left of hs[j] -> hs[j + 1] (inside the ccw triangle).
          if (f->vertex(CdtPlus::ccw(e)) != hs[j]) f = f->neighbor(e);
          if (r.owner[side].emplace(f, static_cast<int>(ti)).second) queue.push_back(f);
        }
      }
    }
    while (!queue.empty()) {
      auto f = queue.back();
      queue.pop_back();
      const int t = r.owner[side].at(f);
      for (int e = 0; e < 3; ++e) {
        if (pieces.count(edgeKey(r.idx(f->vertex(CdtPlus::cw(e))), r.idx(f->vertex(CdtPlus::ccw(e))))))
          continue;
        auto g = f->neighbor(e);
        if (r.cdt.is_infinite(g)) continue;
        if (r.owner[side].emplace(g, t).second) queue.push_back(g);
      }
    }
  }
  // A dropped component: the faces of A n B connected to the one the point lies in.
  if (drops)
    for (const Eigen::Vector2d& p : *drops) {
      auto f = r.cdt.locate(K::Point_2(p.x(), p.y()));
      if (!r.cdt.is_infinite(f) && !r.inA(f) && !r.inB(f)) {
        if (!r.capped.count(f)) addCap(r, f);
        continue;
      }
      if (r.cdt.is_infinite(f) || !r.inA(f) || !r.inB(f)) return false;
      if (!r.dropped.insert(f).second) continue;
      std::vector<CdtPlus::Face_handle> stack{f};
      while (!stack.empty()) {
        auto g = stack.back();
        stack.pop_back();
        for (int e = 0; e < 3; ++e) {
          auto h = g->neighbor(e);
          if (r.cdt.is_infinite(h) || !r.inA(h) || !r.inB(h) || !r.dropped.insert(h).second) continue;
          stack.push_back(h);
        }
      }
    }
  // Faces inside a strip: its edges are constraints, so a face lies wholly
  // inside or outside, and its exact centroid decides.
  if (quads.empty() && bridges.empty()) return true;
  auto inside = [](const Quad& q, const K::Point_2& g) {
    for (int i = 0; i < 4; ++i)
      if (CGAL::orientation(K::Point_2(q[i].x(), q[i].y()), K::Point_2(q[(i + 1) % 4].x(), q[(i + 1) % 4].y()), g) !=
          CGAL::LEFT_TURN)
        return false;
    return true;
  };
  for (auto f = r.cdt.finite_faces_begin(); f != r.cdt.finite_faces_end(); ++f) {
    const K::Point_2 g = CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
    for (const Quad& q : quads)
      if (inside(q, g)) {
        r.channel.insert(f);
        break;
      }
    for (const Quad& q : bridges)
      if (inside(q, g)) {
        r.bridge.insert(f);
        break;
      }
  }
  return true;
}

}  // namespace bf::prism
