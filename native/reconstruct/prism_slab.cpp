// Mid-height prisms for one slab (see prism_slab.h).  The refinement at
// mid-height is CGAL's constrained Delaunay triangulation with intersecting
// constraints, wrapped in Constrained_triangulation_plus_2, which keeps for
// each inserted edge the chain of vertices that subdivide it.
#include "reconstruct/prism_slab.h"

#include "core/edge_key.h"
#include "core/union_find.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <tuple>

#include <Eigen/Geometry>

namespace bf {
namespace {

// Exact predicates on double coordinates (Exact_predicates_tag): a crossing
// of two constraints is their exact intersection rounded to double (CGAL
// snaps it to an end of the crossed edge in the rare case that the rounded
// point leaves the edge's two faces), so the refinement is a valid
// triangulation within rounding of the exact overlay.  Exact constructions
// (Epeck, Exact_intersections_tag) placed crossings exactly on both edges,
// but took five times as long (Colin27's pial: 512 refinements, 62 s
// against 11 s) and were rounded on output all the same.  Which section
// triangle a face lies in is decided combinatorially, from the chains
// (buildRefinement), so it does not depend on where a crossing was rounded;
// the tetrahedra's orientations are exact on the rounded points.
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// Per vertex and face: a dense id (buildRefinement numbers them all once the
// triangulation is built) for HandleMap; per vertex its Refinement::idx.
struct Ids {
  int id = -1, index = -1;
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<Ids, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, CGAL::Triangulation_face_base_with_info_2<Ids, K>>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using CdtPlus = CGAL::Constrained_triangulation_plus_2<Cdt>;

double orient2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// The part of std::unordered_map that the refinement's
// face and vertex maps use, as vectors indexed by the handles' dense ids.
template <class Handle, class T>
class HandleMap {
 public:
  using Slot = std::pair<Handle, T>;
  size_t count(Handle h) const {
    const size_t i = static_cast<size_t>(h->info().id);
    return i < has_.size() && has_[i];
  }
  std::pair<Slot*, bool> emplace(Handle h, T t) {
    const size_t i = slot(h);
    if (has_[i]) return {&slots_[i], false};
    has_[i] = 1;
    slots_[i] = {h, t};
    return {&slots_[i], true};
  }
  T& operator[](Handle h) { return emplace(h, T()).first->second; }
  const T& at(Handle h) const {
    if (!count(h)) throw std::out_of_range("HandleMap::at");
    return slots_[static_cast<size_t>(h->info().id)].second;
  }
  const Slot* find(Handle h) const { return count(h) ? &slots_[static_cast<size_t>(h->info().id)] : nullptr; }
  const Slot* end() const { return nullptr; }
  void clear() { std::fill(has_.begin(), has_.end(), 0); }

 private:
  size_t slot(Handle h) {
    const int id = h->info().id;
    if (id < 0) throw std::out_of_range("HandleMap: a handle without an id");
    const size_t i = static_cast<size_t>(id);
    if (i >= has_.size()) {
      has_.resize(i + 1, 0);
      slots_.resize(i + 1);
    }
    return i;
  }
  std::vector<char> has_;
  std::vector<Slot> slots_;
};
using FaceMap = HandleMap<CdtPlus::Face_handle, int>;

// The common refinement of both sections' triangulations (and of the
// channel strips) with, per face, the section triangle it lies in.
struct Refinement {
  struct Chain {
    CdtPlus::Constraint_id id;
    int first;  // global id the chain starts at
  };
  CdtPlus cdt;
  std::unordered_map<std::uint64_t, Chain> chains;  // section edge (global ids) -> its chain
  int indexed = 0;  // vertices numbered by idx
  FaceMap owner[2];
  std::unordered_set<CdtPlus::Face_handle> channel, bridge, dropped;

  int idx(CdtPlus::Vertex_handle v) {
    if (v->info().index < 0) v->info().index = indexed++;
    return v->info().index;
  }
  std::vector<CdtPlus::Vertex_handle> chainHandles(int p, int q) const {
    const Chain& c = chains.at(edgeKey(p, q));
    std::vector<CdtPlus::Vertex_handle> hs(cdt.vertices_in_constraint_begin(c.id), cdt.vertices_in_constraint_end(c.id));
    if (c.first != p) std::reverse(hs.begin(), hs.end());
    return hs;
  }
  bool inA(CdtPlus::Face_handle f) const { return owner[0].count(f) > 0; }
  bool inB(CdtPlus::Face_handle f) const { return owner[1].count(f) > 0; }
  bool inM(CdtPlus::Face_handle f) const {
    return (inA(f) && inB(f) && !channel.count(f) && !dropped.count(f)) || bridge.count(f) > 0;
  }
};

using Quad = std::array<Eigen::Vector2d, 4>;  // counter-clockwise

// False when a drop point does not lie in A n B.
bool buildRefinement(const PrismSection* const sections[2], const std::vector<Quad>& quads,
                     const std::vector<Quad>& bridges, Refinement& r,
                     const std::vector<Eigen::Vector2d>* drops = nullptr) {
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

// Connected components of the faces for which `member` holds, across
// refinement edges; infinite faces join the unbounded component when
// `member` holds for them.  Returns the count; label -1 for non-members.
template <class Member, class Label>
int faceComponents(const Refinement& r, Member member, Label& label) {
  label.clear();
  int count = 0;
  std::vector<CdtPlus::Face_handle> stack;
  for (auto f = r.cdt.all_faces_begin(); f != r.cdt.all_faces_end(); ++f) {
    if (label.count(f) || !member(f)) continue;
    label[f] = count;
    stack.push_back(f);
    while (!stack.empty()) {
      auto g = stack.back();
      stack.pop_back();
      for (int e = 0; e < 3; ++e) {
        auto h = g->neighbor(e);
        if (label.count(h) || !member(h)) continue;
        label[h] = count;
        stack.push_back(h);
      }
    }
    ++count;
  }
  return count;
}

double pointSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Eigen::Vector2d& at) {
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  at = a + t * d;
  return (at - p).norm();
}

// The gap between two segments that do not cross: the shortest of the four
// from an end of one to the other, its ends p (on a) and q (on b).
double segmentGap(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1, const Eigen::Vector2d& b0,
                  const Eigen::Vector2d& b1, Eigen::Vector2d& p, Eigen::Vector2d& q) {
  Eigen::Vector2d at, bt;
  p = a0, q = b0;
  double d = 1e300;
  const double d1 = pointSegment(a0, b0, b1, at), d2 = pointSegment(a1, b0, b1, bt);
  if (d1 < d) d = d1, p = a0, q = at;
  if (d2 < d) d = d2, p = a1, q = bt;
  const double d3 = pointSegment(b0, a0, a1, at), d4 = pointSegment(b1, a0, a1, bt);
  if (d3 < d) d = d3, p = at, q = b0;
  if (d4 < d) d = d4, p = bt, q = b1;
  return d;
}

// The segments within `reach` of each other, from a uniform grid of cells
// `reach` wide (fixed-radius near neighbours; Bentley, Stanat & Williams
// 1977) in place of all pairs: near(i) lists every j whose bounding box comes
// within reach of i's, in ascending order, so that a caller visiting them
// meets the pairs closer than reach in the order a loop over all pairs
// would, and keeps the same first of equal candidates.
class SegmentGrid {
 public:
  SegmentGrid(const std::vector<std::array<Eigen::Vector2d, 2>>& segments, double reach) : segments_(segments) {
    if (segments.empty()) return;
    lo_ = hi_ = segments[0][0];
    for (const auto& s : segments)
      for (const auto& p : s) lo_ = lo_.cwiseMin(p), hi_ = hi_.cwiseMax(p);
    const double extent = (hi_ - lo_).maxCoeff();
    // Rounding of the distances below: a pair at reach must not fall between cells.
    reach_ = reach * (1 + 1e-9) + 1e-9;
    if (!(reach_ < 1e300)) reach_ = 1e300;  // unbounded: one cell
    cell_ = std::max({reach_, extent / 512, 1e-9});
    nx_ = static_cast<int>((hi_.x() - lo_.x()) / cell_) + 1;
    ny_ = static_cast<int>((hi_.y() - lo_.y()) / cell_) + 1;
    cells_.resize(static_cast<size_t>(nx_) * ny_);
    for (size_t i = 0; i < segments.size(); ++i) {
      const auto [x0, y0, x1, y1] = range(segments[i], 0.0);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) cells_[static_cast<size_t>(y) * nx_ + x].push_back(static_cast<int>(i));
    }
  }
  void near(size_t i, std::vector<int>& out) const {
    out.clear();
    const auto [x0, y0, x1, y1] = range(segments_[i], reach_);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const auto& c = cells_[static_cast<size_t>(y) * nx_ + x];
        out.insert(out.end(), c.begin(), c.end());
      }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

 private:
  std::array<int, 4> range(const std::array<Eigen::Vector2d, 2>& s, double margin) const {
    auto index = [&](double v, double lo, int n) {  // clamped before the conversion: a margin may be infinite
      const double c = std::floor((v - lo) / cell_);
      return c < 0 ? 0 : c >= n - 1 ? n - 1 : static_cast<int>(c);
    };
    return {index(std::min(s[0].x(), s[1].x()) - margin, lo_.x(), nx_),
            index(std::min(s[0].y(), s[1].y()) - margin, lo_.y(), ny_),
            index(std::max(s[0].x(), s[1].x()) + margin, lo_.x(), nx_),
            index(std::max(s[0].y(), s[1].y()) + margin, lo_.y(), ny_)};
  }

  const std::vector<std::array<Eigen::Vector2d, 2>>& segments_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero(), hi_ = Eigen::Vector2d::Zero();
  double reach_ = 0, cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> cells_;
};

// A boundary segment of a piece (of the complement, or of the solid) that
// a candidate may join to another piece.
struct GapSegment {
  Eigen::Vector2d a, b;
  int piece = 0;   // below the caller's piece count
  int label = -1;  // the piece's label (ChannelRequest); -1: none, joins nothing
  int group = 0;   // only segments of one group are joined (the component of M they border)
};

// Per pair of pieces with different labels, the first not `skipLabel`, the
// shortest gap between their segments, longer than 1e-4 mm and at most
// maxLength, appended to `out`; among equal ones the first in the order of a
// loop over all pairs.
void shortestGaps(const std::vector<GapSegment>& segments, int pieces, int skipLabel, bool bridge, double maxLength,
                  std::vector<ChannelCandidate>& out) {
  std::vector<std::array<Eigen::Vector2d, 2>> ends;
  for (const GapSegment& s : segments) ends.push_back({s.a, s.b});
  const SegmentGrid grid(ends, maxLength);
  std::unordered_map<long long, size_t> best;  // (piece x, piece y) -> candidate
  std::vector<int> near;
  for (size_t i = 0; i < segments.size(); ++i) {
    const GapSegment& s = segments[i];
    if (s.label < 0 || s.label == skipLabel) continue;
    grid.near(i, near);
    for (const int j : near) {
      const GapSegment& t = segments[j];
      if (t.group != s.group || t.piece == s.piece || t.label < 0 || t.label == s.label) continue;
      ChannelCandidate c{0.0, s.label, t.label, s.a, t.a, bridge};
      c.length = segmentGap(s.a, s.b, t.a, t.b, c.p, c.q);
      if (!(c.length > 1e-4) || c.length > maxLength) continue;
      const long long key = static_cast<long long>(std::min(s.piece, t.piece)) * pieces + std::max(s.piece, t.piece);
      auto [it, fresh] = best.emplace(key, out.size());
      if (fresh)
        out.push_back(c);
      else if (c.length < out[it->second].length)
        out[it->second] = c;
    }
  }
}

Eigen::Vector2d toEigen(const K::Point_2& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }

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

// Bridge candidates: per pair of section regions (of either section) with
// different solid labels, one of them not the main solid, the shortest
// segment between their contours in projection.
void bridgeCandidates(const PrismSection* const sections[2], Refinement& r, const ChannelRequest& request,
                      std::vector<ChannelCandidate>& out) {
  std::vector<GapSegment> segments;  // pieces: the sections' regions
  std::vector<int> regionLabel;
  for (int side = 0; side < 2; ++side) {
    const PrismSection& s = *sections[side];
    std::unordered_map<std::uint64_t, std::vector<int>> byEdge;
    int count = 0;
    std::vector<int> region = triangleRegions(s, byEdge, count);
    const int first = static_cast<int>(regionLabel.size());
    for (int& x : region) x += first;
    regionLabel.resize(first + count, -1);
    const auto& labels = *request.insideLabel[side];
    const auto& P = *s.points;
    for (size_t e = 0; e < s.contourEdges.size(); ++e) {
      const auto& tris = byEdge[edgeKey(s.contourEdges[e][0], s.contourEdges[e][1])];
      if (tris.empty()) continue;
      const int id = region[tris.front()];
      regionLabel[id] = labels[e];
      segments.push_back({P[s.contourEdges[e][0]], P[s.contourEdges[e][1]], id});
    }
  }
  for (GapSegment& g : segments) g.label = regionLabel[g.piece];
  shortestGaps(segments, static_cast<int>(regionLabel.size()), request.mainSolid, true, request.maxLength, out);
  (void)r;
}

// Channel candidates for one slab from the plain refinement: between pieces
// of the complement of M = A n B that border the same component of M and
// carry different labels (one of them not the outside), per pair of pieces
// the shortest segment between their boundaries across that component.
std::vector<ChannelCandidate> candidatesFrom(const PrismSection* const sections[2], Refinement& r,
                                             const ChannelRequest& request) {
  // Sub-edge (refinement indices) -> label outside the section edge it is part of.
  std::unordered_map<std::uint64_t, int> edgeLabel;
  for (int side = 0; side < 2; ++side) {
    const PrismSection& s = *sections[side];
    const auto& labels = *request.outsideLabel[side];
    for (size_t e = 0; e < s.contourEdges.size(); ++e) {
      const auto hs = r.chainHandles(s.base + s.contourEdges[e][0], s.base + s.contourEdges[e][1]);
      for (size_t j = 0; j + 1 < hs.size(); ++j) edgeLabel[edgeKey(r.idx(hs[j]), r.idx(hs[j + 1]))] = labels[e];
    }
  }
  FaceMap mLabel, gapLabel;
  faceComponents(r, [&](CdtPlus::Face_handle f) { return !r.cdt.is_infinite(f) && r.inM(f); }, mLabel);
  const int gaps = faceComponents(r, [&](CdtPlus::Face_handle f) { return r.cdt.is_infinite(f) || !r.inM(f); }, gapLabel);
  std::vector<int> pieceLabel(gaps, -1);
  std::vector<GapSegment> boundary;  // pieces: the gaps (complement components); groups: M's components
  for (auto f = r.cdt.finite_faces_begin(); f != r.cdt.finite_faces_end(); ++f) {
    if (!r.inM(f)) continue;
    for (int e = 0; e < 3; ++e) {
      auto g = f->neighbor(e);
      if (!r.cdt.is_infinite(g) && r.inM(g)) continue;
      auto va = f->vertex(CdtPlus::cw(e)), vb = f->vertex(CdtPlus::ccw(e));
      const int gap = gapLabel.at(g);
      if (auto it = edgeLabel.find(edgeKey(r.idx(va), r.idx(vb))); it != edgeLabel.end() && pieceLabel[gap] < 0)
        pieceLabel[gap] = it->second;
      boundary.push_back({toEigen(va->point()), toEigen(vb->point()), gap, -1, mLabel.at(f)});
    }
  }
  std::vector<ChannelCandidate> candidates;
  for (GapSegment& g : boundary) g.label = pieceLabel[g.piece];
  shortestGaps(boundary, gaps, request.outside, false, request.maxLength, candidates);
  if (request.insideLabel[0] && request.insideLabel[1]) bridgeCandidates(sections, r, request, candidates);
  // In the order of the refinement, not of the hash map.
  std::sort(candidates.begin(), candidates.end(), [](const ChannelCandidate& a, const ChannelCandidate& b) {
    return std::tie(a.length, a.bridge, a.labelX, a.labelY) < std::tie(b.length, b.bridge, b.labelX, b.labelY);
  });
  return candidates;
}

// The strip of a channel: it overlaps both pieces by its half-width, so it
// opens into them across their boundary instead of touching it.
Quad channelStrip(const ChannelCandidate& c, double w) {
  const Eigen::Vector2d d = (c.q - c.p) / c.length, n(-d.y(), d.x());
  const Eigen::Vector2d p = c.p - w * d, q = c.q + w * d;
  return {p - w * n, q - w * n, q + w * n, p + w * n};
}

// Topology of the three-layer slab A x [zA, z1] u M x [z1, z2] u B x [z2, zB]
// from the refinement: its pieces (section regions glued through M) and its
// Euler characteristic chi(A) + chi(B) + chi(M) - chi(A n M) - chi(B n M),
// each a set of refinement faces.
std::pair<int, long long> slabTopology(Refinement& r) {
  std::vector<CdtPlus::Face_handle> faces;
  for (auto f = r.cdt.finite_faces_begin(); f != r.cdt.finite_faces_end(); ++f) faces.push_back(f);
  auto chi = [&](auto member) {
    std::vector<char> vertices(r.indexed, 0);
    long long c = 0;
    for (auto f : faces) {
      if (!member(f)) continue;
      ++c;
      for (int i = 0; i < 3; ++i) {
        const int a = r.idx(f->vertex(i));
        r.idx(f->vertex((i + 1) % 3));  // numbered in the same order as ever (buildSlab's diagonals follow it)
        if (static_cast<size_t>(a) >= vertices.size()) vertices.resize(a + 1, 0);
        if (!vertices[a]) vertices[a] = 1, ++c;
        // The edge (i, i + 1), once: from the member face of lower id across it.
        const auto g = f->neighbor((i + 2) % 3);
        if (!member(g) || f->info().id < g->info().id) --c;
      }
    }
    return c;
  };
  auto inA = [&](CdtPlus::Face_handle f) { return r.inA(f); };
  auto inB = [&](CdtPlus::Face_handle f) { return r.inB(f); };
  auto inM = [&](CdtPlus::Face_handle f) { return r.inM(f); };
  const long long x = chi(inA) + chi(inB) + chi(inM) - chi([&](CdtPlus::Face_handle f) { return r.inA(f) && r.inM(f); }) -
                      chi([&](CdtPlus::Face_handle f) { return r.inB(f) && r.inM(f); });
  // Pieces: components of A, B and M faces, joined where M shares a face with A or B.
  FaceMap la, lb, lm;
  const int na = faceComponents(r, [&](CdtPlus::Face_handle f) { return !r.cdt.is_infinite(f) && inA(f); }, la);
  const int nb = faceComponents(r, [&](CdtPlus::Face_handle f) { return !r.cdt.is_infinite(f) && inB(f); }, lb);
  const int nm = faceComponents(r, [&](CdtPlus::Face_handle f) { return !r.cdt.is_infinite(f) && inM(f); }, lm);
  UnionFind pieceSets(na + nb + nm);
  int pieces = na + nb + nm;
  for (auto f : faces) {
    if (!inM(f)) continue;
    const int m = na + nb + lm.at(f);
    if (inA(f) && pieceSets.unite(la.at(f), m)) --pieces;
    if (inB(f) && pieceSets.unite(na + lb.at(f), m)) --pieces;
  }
  return {pieces, x};
}

// The cut refinement is used when each channel merges two complement pieces
// and each bridge two solid pieces, nothing else changes (the Euler
// characteristic falls by one per strip), and the surface stays a manifold:
// M in at most one fan at each vertex and, where M and a section's solid
// both meet a vertex, sharing a face there (otherwise the two layers touch
// in a point), and no edge with the section's solid on one side only and M
// on the other only (four faces at the edge).
PlainRefinementCounts plainCounts(Refinement& plain) {
  FaceMap label;
  PlainRefinementCounts c;
  c.known = true;
  c.gaps = faceComponents(plain, [&plain](CdtPlus::Face_handle f) { return plain.cdt.is_infinite(f) || !plain.inM(f); }, label);
  std::tie(c.pieces, c.euler) = slabTopology(plain);
  return c;
}

// `drops`: overlap components left out of the cut that `plain` has.
bool cutValid(const PlainRefinementCounts& plain, Refinement& cut, int channels, int bridges, int drops) {
  FaceMap label;
  auto gap = [](const Refinement& r) {
    return [&r](CdtPlus::Face_handle f) { return r.cdt.is_infinite(f) || !r.inM(f); };
  };
  if (faceComponents(cut, gap(cut), label) + channels != plain.gaps) return false;
  const auto after = slabTopology(cut);
  // A drop splits at most one piece (its two regions joined elsewhere in the slab, or not).
  if (after.first + bridges < plain.pieces || after.first + bridges > plain.pieces + drops ||
      after.second + channels + bridges - drops != plain.euler)
    return false;
  auto m = [&](CdtPlus::Face_handle f) { return !cut.cdt.is_infinite(f) && cut.inM(f); };
  for (auto v = cut.cdt.finite_vertices_begin(); v != cut.cdt.finite_vertices_end(); ++v) {
    auto f = cut.cdt.incident_faces(v), done = f;
    int changes = 0;
    bool anyM = false, anyA = false, anyB = false, sharedA = false, sharedB = false;
    do {
      auto g = f;
      ++g;
      changes += m(f) != m(g);
      const bool finite = !cut.cdt.is_infinite(f);
      const bool a = finite && cut.inA(f), b = finite && cut.inB(f);
      anyM = anyM || m(f);
      anyA = anyA || a;
      anyB = anyB || b;
      sharedA = sharedA || (a && m(f));
      sharedB = sharedB || (b && m(f));
    } while (++f != done);
    if (changes > 2) return false;
    if (anyM && ((anyA && !sharedA) || (anyB && !sharedB))) return false;
  }
  for (auto e = cut.cdt.finite_edges_begin(); e != cut.cdt.finite_edges_end(); ++e) {
    auto f = e->first, g = f->neighbor(e->second);
    for (int side = 0; side < 2; ++side) {
      auto in = [&](CdtPlus::Face_handle h) {
        return !cut.cdt.is_infinite(h) && (side == 0 ? cut.inA(h) : cut.inB(h));
      };
      if ((in(f) && !m(f) && !in(g) && m(g)) || (in(g) && !m(g) && !in(f) && m(f))) return false;
    }
  }
  return true;
}

// The slab from a refinement: two layers meeting at mid-height (no
// channels), or three with the middle layer M = A n B minus the channels.
Result<PrismSlab> buildSlab(const PrismSection* const sections[2], Refinement& r, int firstNewId, bool threeLayers) {
  const PrismSection& A = *sections[0];
  const PrismSection& B = *sections[1];
  PrismSlab out;
  const double zA = A.offset, zB = B.offset;
  const double zm = 0.5 * (zA + zB);
  const double zTop[2] = {threeLayers ? zA + (zB - zA) / 3.0 : zm, threeLayers ? zA + 2.0 * (zB - zA) / 3.0 : zm};
  CdtPlus& cdt = r.cdt;

  HandleMap<CdtPlus::Vertex_handle, int> mid[2];
  // The copy of a refinement vertex at layer `side`'s height (one copy when
  // the layers meet at mid-height).
  auto midId = [&](CdtPlus::Vertex_handle v, int side) {
    auto& map = mid[threeLayers ? side : 0];
    auto [it, fresh] = map.emplace(v, firstNewId + static_cast<int>(out.newPoints.size()));
    if (fresh) out.newPoints.emplace_back(CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y()), zTop[side]);
    return it->second;
  };
  auto position = [&](int g, const PrismSection& s) -> Eigen::Vector3d {
    if (g >= firstNewId) return out.newPoints[g - firstNewId];
    const Eigen::Vector2d& p = (*s.points)[g - s.base];
    return {p.x(), p.y(), s.offset};
  };
  auto chain = [&](int p, int q, int side) {
    std::vector<int> ids;
    for (auto h : r.chainHandles(p, q)) ids.push_back(midId(h, side));
    return ids;
  };
  // The wall under (A) or over (B) the section edge p -> q, as triangles
  // facing right of p -> q.  The same edge gives the same triangles from
  // either column, so neighbouring columns conform.
  auto wall = [&](int p, int q, bool below, std::vector<std::array<int, 3>>& tris) {
    // Fanned from the lower id whichever way the edge is walked.
    const bool flip = p > q;
    if (flip) std::swap(p, q);
    const std::vector<int> c = chain(p, q, below ? 0 : 1);
    const size_t n = c.size() - 1;
    const size_t first = tris.size();
    if (below) {
      tris.push_back({p, q, c[n]});
      for (size_t i = 0; i < n; ++i) tris.push_back({p, c[i + 1], c[i]});
    } else {
      tris.push_back({c[n], q, p});
      for (size_t i = 0; i < n; ++i) tris.push_back({c[i], c[i + 1], p});
    }
    if (flip)
      for (size_t i = first; i < tris.size(); ++i) std::swap(tris[i][1], tris[i][2]);
  };
  auto point3 = [&](const Eigen::Vector3d& p) { return K::Point_3(p.x(), p.y(), p.z()); };
  // Tetrahedra coning a closed convex cell's outward boundary from a point inside.
  auto cone = [&](const std::vector<std::array<int, 3>>& boundary, int centre, const PrismSection& s) -> bool {
    const K::Point_3 pc3 = point3(position(centre, s));
    for (const auto& b : boundary) {
      // Exact orientation: slivers from nearly coincident crossings are
      // thin but valid; only a flat tetrahedron is an error.
      const auto o =
          CGAL::orientation(point3(position(b[0], s)), point3(position(b[1], s)), point3(position(b[2], s)), pc3);
      if (o == CGAL::COPLANAR) return false;
      if (o == CGAL::POSITIVE)
        out.tets.push_back({b[0], b[1], b[2], centre});
      else
        out.tets.push_back({b[0], b[2], b[1], centre});
    }
    return true;
  };
  const std::string where = "mid-height prisms between sections at " + std::to_string(A.offset) + " and " +
                            std::to_string(B.offset) + " mm: a degenerate column";

  // Refinement faces: tops of A's columns, bottoms of B's; what the middle
  // layer (or, with two layers, the other section) does not cover is surface.
  std::vector<std::vector<std::array<int, 3>>> capOf[2];
  capOf[0].resize(A.triangles.size());
  capOf[1].resize(B.triangles.size());
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    const auto ia = r.owner[0].find(f), ib = r.owner[1].find(f);
    const int ta = ia == r.owner[0].end() ? -1 : ia->second;
    const int tb = ib == r.owner[1].end() ? -1 : ib->second;
    const bool covered = threeLayers ? r.inM(f) : (ta >= 0 && tb >= 0);
    if (ta < 0 && tb < 0 && !covered) continue;
    auto up = [&](int side) {  // ccw: facing +w
      return std::array<int, 3>{midId(f->vertex(0), side), midId(f->vertex(1), side), midId(f->vertex(2), side)};
    };
    const std::array<int, 3> upA = ta >= 0 ? up(0) : std::array<int, 3>{}, upB = tb >= 0 ? up(1) : std::array<int, 3>{};
    if (ta >= 0) capOf[0][ta].push_back(upA);
    if (tb >= 0) capOf[1][tb].push_back(upB);
    if (ta >= 0 && !covered) out.faces.push_back(upA);                    // solid below
    if (tb >= 0 && !covered) out.faces.push_back({upB[0], upB[2], upB[1]});  // solid above
    if (!threeLayers || !covered) continue;
    // The middle layer over f: a triangular prism between z1 and z2, its
    // sides split by the diagonal from the lower-index vertex's bottom (the
    // same split from the prism across the edge), coned from its centre.
    // A bridge's middle is surface where no section's solid lies under (over) it.
    const std::array<int, 3> downM = ta >= 0 ? std::array<int, 3>{upA[0], upA[2], upA[1]}
                                             : std::array<int, 3>{midId(f->vertex(0), 0), midId(f->vertex(2), 0),
                                                                  midId(f->vertex(1), 0)};
    const std::array<int, 3> upM = tb >= 0 ? upB : up(1);
    if (ta < 0) out.faces.push_back(downM);
    if (tb < 0) out.faces.push_back(upM);
    std::vector<std::array<int, 3>> boundary{downM, upM};
    for (int i = 0; i < 3; ++i) {
      auto va = f->vertex(i), vb = f->vertex((i + 1) % 3);
      const int a1 = midId(va, 0), b1 = midId(vb, 0), a2 = midId(va, 1), b2 = midId(vb, 1);
      std::array<int, 3> t1, t2;
      if (r.idx(va) < r.idx(vb)) {
        t1 = {a1, b1, b2};
        t2 = {a1, b2, a2};
      } else {
        t1 = {a1, b1, a2};
        t2 = {b1, b2, a2};
      }
      boundary.push_back(t1);
      boundary.push_back(t2);
      auto across = f->neighbor((i + 2) % 3);  // the face across edge (va, vb)
      if (cdt.is_infinite(across) || !r.inM(across)) {
        out.faces.push_back(t1);
        out.faces.push_back(t2);
      }
    }
    const Eigen::Vector2d c2 =
        (toEigen(f->vertex(0)->point()) + toEigen(f->vertex(1)->point()) + toEigen(f->vertex(2)->point())) / 3.0;
    const int centre = firstNewId + static_cast<int>(out.newPoints.size());
    out.newPoints.emplace_back(c2.x(), c2.y(), 0.5 * (zTop[0] + zTop[1]));
    if (!cone(boundary, centre, A)) return Result<PrismSlab>::fail(where);
  }

  for (int side = 0; side < 2; ++side) {
    const PrismSection& s = *sections[side];
    const bool below = side == 0;  // A's columns lie below the middle
    std::unordered_map<std::uint64_t, int> third;  // contour edge -> the third vertex of its internal triangle
    for (size_t ti = 0; ti < s.triangles.size(); ++ti) {
      std::array<int, 3> t = s.triangles[ti];
      const auto& P = *s.points;
      if (orient2d(P[t[0]], P[t[1]], P[t[2]]) < 0) std::swap(t[1], t[2]);
      for (int i = 0; i < 3; ++i) third[edgeKey(t[i], t[(i + 1) % 3])] = t[(i + 2) % 3];
      const std::array<int, 3> g{s.base + t[0], s.base + t[1], s.base + t[2]};
      // The section triangle, outward (down for A, up for B): cancels with
      // the slab on the other side of the plane, or caps the stack.
      if (below)
        out.faces.push_back({g[0], g[2], g[1]});
      else
        out.faces.push_back(g);
      // The column: a convex prism over t, coned from its centre.
      std::vector<std::array<int, 3>> boundary = capOf[side][ti];
      boundary.push_back(g);
      for (int i = 0; i < 3; ++i) wall(g[i], g[(i + 1) % 3], below, boundary);
      const Eigen::Vector2d c2 = (P[t[0]] + P[t[1]] + P[t[2]]) / 3.0;
      const int centre = firstNewId + static_cast<int>(out.newPoints.size());
      out.newPoints.emplace_back(c2.x(), c2.y(), 0.5 * (s.offset + zTop[side]));
      if (!cone(boundary, centre, s)) return Result<PrismSlab>::fail(where);
    }
    // Walls along the contours face away from the solid.
    for (const auto& e : s.contourEdges) {
      const auto& P = *s.points;
      const auto found = third.find(edgeKey(e[0], e[1]));
      if (found == third.end())
        return Result<PrismSlab>::fail("mid-height prisms: a contour edge of the section at " +
                                       std::to_string(s.offset) + " mm borders no internal triangle");
      const int c = found->second;
      const bool insideLeft = orient2d(P[e[0]], P[e[1]], P[c]) > 0;
      const int p = s.base + (insideLeft ? e[0] : e[1]), q = s.base + (insideLeft ? e[1] : e[0]);
      wall(p, q, below, out.faces);
    }
  }
  return out;
}

}  // namespace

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
                                      const std::vector<int>& regionB) {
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
  // Per face inside a section, its region there: from the contour edges it borders, flooded across the others.
  std::unordered_map<CdtPlus::Face_handle, int> region[2];
  for (int side = 0; side < 2; ++side) {
    const int bit = 1 << side;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
      if (!(parity.at(f) & bit) || region[side].count(f)) continue;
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
          if (cdt.is_infinite(h) || !(parity.at(h) & bit) || region[side].count(h)) continue;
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
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (parity.at(f) != 3 || seen.count(f)) continue;
    OverlapLink link;
    link.regionA = region[0].at(f);
    link.regionB = region[1].at(f);
    std::unordered_set<int> vertices;
    std::unordered_set<std::uint64_t> edges;
    long long chi = 0;
    double largest = -1.0;
    std::vector<CdtPlus::Face_handle> stack{f};
    seen.insert(f);
    while (!stack.empty()) {
      auto g = stack.back();
      stack.pop_back();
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
        if (cdt.is_infinite(h) || parity.at(h) != 3 || !seen.insert(h).second) continue;
        stack.push_back(h);
      }
    }
    link.disk = chi == 1;
    if (link.regionA >= 0 && link.regionB >= 0) links.push_back(link);
  }
  return links;
}

std::vector<ChannelCandidate> channelCandidates(const PrismSection& A, const PrismSection& B,
                                               const ChannelRequest& request,
                                               const std::vector<Eigen::Vector2d>* drops,
                                               PlainRefinementCounts* counts, Result<PrismSlab>* plainSlab,
                                               int firstNewId) {
  const PrismSection* const sections[2] = {&A, &B};
  auto refinement = std::make_unique<Refinement>();
  bool dropped = drops && !drops->empty();
  if (dropped && !buildRefinement(sections, {}, {}, *refinement, drops)) {
    refinement = std::make_unique<Refinement>();  // a drop not in A n B: the candidates of the plain slab
    dropped = false;
  }
  if (!dropped) buildRefinement(sections, {}, {}, *refinement);
  Refinement& base = *refinement;
  if (base.cdt.number_of_faces() == 0) return {};
  auto candidates = candidatesFrom(sections, base, request);
  if (candidates.empty()) return candidates;
  // The refinement has every vertex numbered (all lie on section edges), so
  // reading it leaves it as prismSlab would build it.
  if (plainSlab && !dropped) *plainSlab = buildSlab(sections, base, firstNewId, false);
  if (counts) *counts = plainCounts(base);
  return candidates;
}

Result<PrismSlab> prismSlab(const PrismSection& A, const PrismSection& B, int firstNewId,
                            const std::vector<ChannelCandidate>* channels, double halfWidth,
                            const std::vector<Eigen::Vector2d>* drops, const PlainRefinementCounts* known) {
  const PrismSection* const sections[2] = {&A, &B};
  const bool cutting = channels && !channels->empty();
  const int dropCount = drops ? static_cast<int>(drops->size()) : 0;
  // Known counts are those of the refinement with the drops: the cut is compared with them.
  const bool useKnown = cutting && known && known->known;
  Refinement plain;
  PlainRefinementCounts base;
  if (!useKnown) {
    buildRefinement(sections, {}, {}, plain);
    if (plain.cdt.number_of_faces() == 0) return PrismSlab{};
    if (cutting || dropCount > 0) base = plainCounts(plain);
  }
  // The three-layer slab with these strips and all the drops, if it passes the checks.
  auto attempt = [&](const std::vector<ChannelCandidate>* strips, PrismSlab& slab) {
    std::vector<Quad> quads, bridges;
    if (strips)
      for (const auto& c : *strips) (c.bridge ? bridges : quads).push_back(channelStrip(c, halfWidth));
    if (quads.empty() && bridges.empty() && dropCount == 0) return false;
    Refinement cut;
    if (!buildRefinement(sections, quads, bridges, cut, drops)) return false;
    if (!cutValid(useKnown ? *known : base, cut, static_cast<int>(quads.size()), static_cast<int>(bridges.size()),
                  useKnown ? 0 : dropCount))
      return false;
    auto built = buildSlab(sections, cut, firstNewId, true);
    if (!built) return false;
    slab = std::move(*built);
    slab.channels = static_cast<int>(quads.size());
    slab.bridges = static_cast<int>(bridges.size());
    slab.cuts = dropCount;
    return true;
  };
  PrismSlab slab;
  if (cutting) {
    if (attempt(channels, slab)) return slab;
    // One strip that fails the checks (a long one crossing more than one
    // complement piece) must not cost the others: without the longest
    // strips, a few times.
    std::vector<ChannelCandidate> fewer = *channels;
    std::stable_sort(fewer.begin(), fewer.end(),
                     [](const ChannelCandidate& a, const ChannelCandidate& b) { return a.length < b.length; });
    for (int retry = 0; retry < 3 && fewer.size() > 1; ++retry) {
      fewer.pop_back();
      if (attempt(&fewer, slab)) return slab;
    }
    if (useKnown) return Result<PrismSlab>::fail("mid-height prisms: the channels were rejected");
  }
  if (dropCount > 0 && attempt(nullptr, slab)) return slab;
  return buildSlab(sections, plain, firstNewId, false);
}

}  // namespace bf
