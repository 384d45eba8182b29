// Sulcal channel and bridge candidates of one slab (prism_slab.h,
// channelCandidates): where the overlap rule closes a thin oblique sulcus
// into a cavity, or cuts a thin oblique blade off as an island, the shortest
// strip across the overlap (channel) or across the gap (bridge) that would
// undo it.  Only candidates are found here: the caller chooses among them
// over the whole stack (sulcal_channels.cpp, complement_loops.cpp), since
// whether a channel closes a loop is not a property of one slab.
#include "reconstruct/prism_refinement.h"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "core/edge_key.h"

namespace bf {

using prism::buildRefinement;
using prism::buildSlab;
using prism::CdtPlus;
using prism::FaceMap;
using prism::faceComponents;
using prism::GapSegment;
using prism::plainCounts;
using prism::Refinement;
using prism::shortestGaps;
using prism::toEigen;
using prism::triangleRegions;

namespace {

// Bridge candidates: per pair of section regions (of either section) with
// different solid labels, one of them not the main solid, the shortest
// segment between their contours in projection.
void bridgeCandidates(const PrismSection* const sections[2], const ChannelRequest& request,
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
  if (request.insideLabel[0] && request.insideLabel[1]) bridgeCandidates(sections, request, candidates);
  // In the order of the refinement, not of the hash map.
  std::sort(candidates.begin(), candidates.end(), [](const ChannelCandidate& a, const ChannelCandidate& b) {
    return std::tie(a.length, a.bridge, a.labelX, a.labelY) < std::tie(b.length, b.bridge, b.labelX, b.labelY);
  });
  return candidates;
}

}  // namespace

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

}  // namespace bf
