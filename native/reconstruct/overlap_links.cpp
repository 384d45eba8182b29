// What tunnel cuts and complement loops read (prism_slab.h, OverlapLink):
// the regions of each section and the components of the overlap A n B that
// join them.  The overlap is read from the arrangement of the two sections'
// contours alone, inside-ness by even-odd parity of contour edges crossed
// from the outside (as pass 1 floods a section's regions,
// section_triangulation.h): the internal triangles do not change the
// overlap, and leaving them out makes this cheap enough to run on every
// slab.  A component is a disk when its Euler characteristic V - E + F is 1,
// counted over its faces.
#include "reconstruct/prism_refinement.h"

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "core/edge_key.h"

namespace bf {

namespace prism {

// The regions of a section: its triangles joined across their non-contour
// edges (a contour edge borders one internal triangle), numbered by first
// triangle; `byEdge` lists the triangles at each edge.
std::vector<int> triangleRegions(const PrismSection& s, std::unordered_map<std::uint64_t, std::vector<int>>& byEdge,
                                 int& count) {
  byEdge.clear();
  for (size_t t = 0; t < s.triangles.size(); ++t)
    for (int i = 0; i < 3; ++i) byEdge[edgeKey(s.triangles[t][i], s.triangles[t][(i + 1) % 3])].push_back(static_cast<int>(t));
  std::vector<int> region(s.triangles.size(), -1);
  count = 0;
  for (size_t t0 = 0; t0 < s.triangles.size(); ++t0) {
    if (region[t0] >= 0) continue;
    const int id = count++;
    std::vector<int> stack{static_cast<int>(t0)};
    region[t0] = id;
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      for (int i = 0; i < 3; ++i)
        for (int u : byEdge[edgeKey(s.triangles[t][i], s.triangles[t][(i + 1) % 3])])
          if (region[u] < 0) {
            region[u] = id;
            stack.push_back(u);
          }
    }
  }
  return region;
}

}  // namespace prism

using prism::CdtPlus;
using prism::K;
using prism::orient2d;
using prism::toEigen;
using prism::triangleRegions;

std::vector<int> sectionRegions(const PrismSection& s) {
  std::unordered_map<std::uint64_t, std::vector<int>> byEdge;
  int count = 0;
  const std::vector<int> region = triangleRegions(s, byEdge, count);
  std::vector<int> out;
  out.reserve(s.contourEdges.size());
  for (const auto& e : s.contourEdges) {
    const auto it = byEdge.find(edgeKey(e[0], e[1]));
    out.push_back(it == byEdge.end() || it->second.empty() ? -1 : region[it->second.front()]);
  }
  return out;
}

std::vector<OverlapLink> overlapLinks(const PrismSection& A, const PrismSection& B, const std::vector<int>& regionA,
                                      const std::vector<int>& regionB, bool complement) {
  if (A.contourEdges.empty() || B.contourEdges.empty()) return {};
  const PrismSection* const sections[2] = {&A, &B};
  const std::vector<int>* labels[2] = {&regionA, &regionB};
  // The arrangement of both sections' contours, crossings exact.
  CdtPlus cdt;
  std::vector<CdtPlus::Constraint_id> ids[2];
  for (int side = 0; side < 2; ++side) {
    // Points first, each located from the one before along its contour (as in buildRefinement).
    const auto& P = *sections[side]->points;
    std::vector<CdtPlus::Vertex_handle> handle(P.size());
    CdtPlus::Face_handle hint;
    for (const auto& e : sections[side]->contourEdges)
      for (int a : e) {
        if (handle[a] != CdtPlus::Vertex_handle()) continue;
        handle[a] = cdt.insert(K::Point_2(P[a].x(), P[a].y()), hint);
        hint = handle[a]->face();
      }
    for (const auto& e : sections[side]->contourEdges) ids[side].push_back(cdt.insert_constraint(handle[e[0]], handle[e[1]]));
  }
  std::unordered_map<CdtPlus::Vertex_handle, int> index;
  auto idx = [&](CdtPlus::Vertex_handle v) { return index.emplace(v, static_cast<int>(index.size())).first->second; };
  std::unordered_map<std::uint64_t, int> subEdge[2];  // sub-edge -> contour edge of that side
  for (int side = 0; side < 2; ++side)
    for (size_t e = 0; e < ids[side].size(); ++e) {
      std::vector<CdtPlus::Vertex_handle> hs(cdt.vertices_in_constraint_begin(ids[side][e]),
                                             cdt.vertices_in_constraint_end(ids[side][e]));
      for (size_t j = 0; j + 1 < hs.size(); ++j) subEdge[side].emplace(edgeKey(idx(hs[j]), idx(hs[j + 1])), static_cast<int>(e));
    }
  auto edgeOf = [&](CdtPlus::Face_handle f, int e) {
    return edgeKey(idx(f->vertex(CdtPlus::cw(e))), idx(f->vertex(CdtPlus::ccw(e))));
  };
  // Inside each section: parity of its contour edges crossed from the outside.
  std::unordered_map<CdtPlus::Face_handle, int> parity;  // bit 0: in A, bit 1: in B
  std::vector<CdtPlus::Face_handle> queue;
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f)
    if (cdt.is_infinite(f)) {
      parity.emplace(f, 0);
      queue.push_back(f);
    }
  while (!queue.empty()) {
    auto f = queue.back();
    queue.pop_back();
    const int pf = parity.at(f);
    for (int e = 0; e < 3; ++e) {
      auto g = f->neighbor(e);
      if (parity.count(g)) continue;
      const std::uint64_t key = edgeOf(f, e);
      parity.emplace(g, pf ^ (subEdge[0].count(key) ? 1 : 0) ^ (subEdge[1].count(key) ? 2 : 0));
      queue.push_back(g);
    }
  }
  // Per face inside a section (outside it, for the complement), its region
  // there: from the contour edges it borders, flooded across the others.
  std::unordered_map<CdtPlus::Face_handle, int> region[2];
  auto member = [&](CdtPlus::Face_handle f, int bit) {
    return complement ? !(parity.at(f) & bit) : !cdt.is_infinite(f) && (parity.at(f) & bit);
  };
  for (int side = 0; side < 2; ++side) {
    const int bit = 1 << side;
    for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) {
      if (!member(f, bit) || region[side].count(f)) continue;
      int label = -1;
      std::vector<CdtPlus::Face_handle> members{f}, stack{f};
      region[side].emplace(f, -1);
      while (!stack.empty()) {
        auto g = stack.back();
        stack.pop_back();
        for (int e = 0; e < 3; ++e) {
          const auto it = subEdge[side].find(edgeOf(g, e));
          if (it != subEdge[side].end()) {
            if (label < 0) label = (*labels[side])[it->second];
            continue;
          }
          auto h = g->neighbor(e);
          if (!member(h, bit) || region[side].count(h)) continue;
          region[side].emplace(h, -1);
          members.push_back(h);
          stack.push_back(h);
        }
      }
      for (auto g : members) region[side][g] = label;
    }
  }
  // The components of A n B.
  std::vector<OverlapLink> links;
  std::unordered_set<CdtPlus::Face_handle> seen;
  const int both = complement ? 0 : 3;
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) {
    if (parity.at(f) != both || seen.count(f)) continue;
    OverlapLink link;
    link.regionA = region[0].at(f);
    link.regionB = region[1].at(f);
    std::unordered_set<int> vertices;
    std::unordered_set<std::uint64_t> edges;
    long long chi = 0;
    double largest = -1.0;
    bool unbounded = false;
    std::vector<CdtPlus::Face_handle> stack{f};
    seen.insert(f);
    while (!stack.empty()) {
      auto g = stack.back();
      stack.pop_back();
      if (cdt.is_infinite(g)) {
        unbounded = true;
        for (int e = 0; e < 3; ++e) {
          auto h = g->neighbor(e);
          if (parity.at(h) != both || !seen.insert(h).second) continue;
          stack.push_back(h);
        }
        continue;
      }
      const Eigen::Vector2d p0 = toEigen(g->vertex(0)->point()), p1 = toEigen(g->vertex(1)->point()),
                            p2 = toEigen(g->vertex(2)->point());
      const double area = 0.5 * std::abs(orient2d(p0, p1, p2));
      link.area += area;
      if (area > largest) largest = area, link.inside = (p0 + p1 + p2) / 3.0;
      ++chi;
      for (int e = 0; e < 3; ++e) {
        if (vertices.insert(idx(g->vertex(e))).second) ++chi;
        if (edges.insert(edgeOf(g, e)).second) --chi;
        auto h = g->neighbor(e);
        if ((cdt.is_infinite(h) && !complement) || parity.at(h) != both || !seen.insert(h).second) continue;
        stack.push_back(h);
      }
    }
    link.disk = chi == 1 && !unbounded;
    if (link.regionA >= 0 && link.regionB >= 0) links.push_back(link);
  }
  return links;
}

}  // namespace bf
