// Private to the mid-height prisms (prism_slab.h): the common refinement of
// two sections' triangulations at mid-height, and the passes on it that the
// prism files share.  The refinement is CGAL's constrained Delaunay
// triangulation with intersecting constraints, wrapped in
// Constrained_triangulation_plus_2, which keeps for each inserted edge the
// chain of vertices that subdivide it: the passes read which section edge a
// refinement edge is part of from the chains, never from coordinates.
//
//   prism_refinement.cpp    buildRefinement: the overlay of both sections, channel and bridge strips, drops
//   segment_gaps.cpp        shortestGaps: closest segments between pieces, on a fixed-radius grid
//   channel_candidates.cpp  channelCandidates: channel and bridge candidates of one slab
//   prism_topology.cpp      plainCounts, cutValid: pieces and Euler characteristic of a refinement's slab
//   prism_columns.cpp       buildSlab: the tetrahedra and surface of the slab, column by column
//   overlap_links.cpp       sectionRegions, overlapLinks: the components of A n B and the regions they join
//   prism_slab.cpp          prismSlab: which cut of the slab is kept
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <Eigen/Core>

#include "core/edge_key.h"
#include "reconstruct/prism_slab.h"

namespace bf::prism {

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

inline double orient2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

inline Eigen::Vector2d toEigen(const K::Point_2& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }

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
  // Complement caps (complement_caps.cpp): faces outside both sections (a
  // component of the complement at mid-height) and the faces of one section
  // around them, added to M as a lid; `caps` counts the components capped.
  std::unordered_set<CdtPlus::Face_handle> capped;
  int caps = 0;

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
    return (inA(f) && inB(f) && !channel.count(f) && !dropped.count(f)) || bridge.count(f) > 0 || capped.count(f) > 0;
  }
};

using Quad = std::array<Eigen::Vector2d, 4>;  // counter-clockwise

// The refinement of both sections, the channel strips `quads` and the bridge
// strips `bridges` (prism_refinement.cpp).  `drops`: a point in A n B drops
// its component of A n B from M (a tunnel cut); a point outside both
// sections caps its component of the complement (a complement cap: M gets
// the component and a ring of the faces of one section around it).  False
// when a point lies in one section only.
bool buildRefinement(const PrismSection* const sections[2], const std::vector<Quad>& quads,
                     const std::vector<Quad>& bridges, Refinement& r,
                     const std::vector<Eigen::Vector2d>* drops = nullptr);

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
// loop over all pairs (segment_gaps.cpp).
void shortestGaps(const std::vector<GapSegment>& segments, int pieces, int skipLabel, bool bridge, double maxLength,
                  std::vector<ChannelCandidate>& out);

// The regions of a section: its triangles joined across their non-contour
// edges (a contour edge borders one internal triangle), numbered by first
// triangle; `byEdge` lists the triangles at each edge (overlap_links.cpp).
std::vector<int> triangleRegions(const PrismSection& s, std::unordered_map<std::uint64_t, std::vector<int>>& byEdge,
                                 int& count);

// The counts of the plain refinement that a cut one is compared with
// (prism_topology.cpp).
PlainRefinementCounts plainCounts(Refinement& plain);

// Whether the cut refinement, with these many channel and bridge strips,
// drops and caps that `plain` does not have, gives a slab of the intended
// topology whose surface is a manifold (prism_topology.cpp).
bool cutValid(const PlainRefinementCounts& plain, Refinement& cut, int channels, int bridges, int drops,
              int caps = 0);

// The slab from a refinement: two layers meeting at mid-height (no
// channels), or three with the middle layer M = A n B minus the channels
// (prism_columns.cpp).
Result<PrismSlab> buildSlab(const PrismSection* const sections[2], Refinement& r, int firstNewId, bool threeLayers);

}  // namespace bf::prism
