// The slab between two adjacent sections as two prisms meeting at
// mid-height: each section's solid is extruded half-way towards the other
// section, and at mid-height the two cross-sections are joined through their
// overlap (the union of A x [zA, zm] and B x [zm, zB]).  The Delaunay slab
// (reconstruct_from_contours.cpp, Boissonnat's method) is the reconstruction;
// this is its fallback for a slab whose tetrahedra leave a defect the local
// repair cannot remove or join the contours with another topology than their
// overlap does.  It is valid by construction: the mid-height plane carries
// the common refinement of both sections' triangulations (a constrained
// triangulation of all their edges, crossings inserted), so
//  - the lateral surface is vertical walls along the contours plus the
//    horizontal faces of the symmetric difference A (+) B at mid-height, a
//    2-manifold whose boundary is exactly the two sections' contours (where a
//    contour of A crosses one of B the four quadrants A n B, A \ B, B \ A and
//    neither meet, which is a staircase, not a pinch);
//  - its topology is the overlap topology: regions of A and B are joined when
//    they overlap in projection;
//  - the solid is tetrahedralised column by column: over each triangle of a
//    section the column up to mid-height is a convex prism whose boundary is
//    triangulated (its top by the refinement, its sides by fans shared with
//    the neighbouring columns), coned from its centroid, so the tetrahedra
//    conform to each other, to the Delaunay slabs on either side (which
//    share the section triangles) and to the surface.
// The price is geometric: the surface steps at mid-height, by half the
// horizontal shift of the contours between the sections.
//
// Sulcal channels (channelCandidates, then prismSlab with the chosen ones): the overlap topology closes a thin
// oblique gap of the complement (a sulcus cut at an angle: its cross-sections
// in the two sections do not overlap) into a cavity.  With channels the slab
// gets three layers, A x [zA, z1], M x [z1, z2], B x [z2, zB] at the thirds,
// whose middle M is the overlap A n B minus thin strips ("channels") that join
// two pieces of the complement across it: the slab's complement is that of M,
// so each channel merges two complement pieces (a cavity with the outside or
// with another cavity) without splitting M or pinching it, which would add a
// tunnel instead.  The caller labels the complement outside each contour edge
// and chooses among the candidates over the whole stack, so that no channel
// closes a loop.
//
// Bridges are the dual: a piece of the solid the overlap rule cut off (a thin
// oblique blade whose cross-sections do not overlap: an island) is joined to
// another piece by a strip added to M, across the gap between their contours
// in projection; M is then no longer inside A n B, and where it is not over A
// (under B) its bottom (top) is surface.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "core/result.h"

namespace bf {

struct PrismSection {
  double offset = 0.0;
  const std::vector<Eigen::Vector2d>* points = nullptr;  // (u, v), local ids
  int base = 0;                                          // global id of local point 0
  std::vector<std::array<int, 3>> triangles;             // internal triangles, local ids
  std::vector<std::array<int, 2>> contourEdges;          // local ids
};

// A channel through the overlap between two pieces of the complement, with
// the labels of the regions they belong to (see ChannelRequest).
struct ChannelCandidate {
  double length = 0.0;      // mm, |q - p|
  int labelX = 0, labelY = 0;
  Eigen::Vector2d p, q;     // on the two pieces' boundaries
  bool bridge = false;      // joins two solid pieces (labels of ChannelRequest::insideLabel)
};

struct PrismSlab {
  std::vector<Eigen::Vector3d> newPoints;  // (u, v, w); global ids firstNewId, firstNewId + 1, ...
  std::vector<std::array<int, 3>> faces;   // outward; includes both sections' internal triangles
  std::vector<std::array<int, 4>> tets;    // positively oriented
  int channels = 0;                        // sulcal channels cut (three layers when > 0)
  int bridges = 0;                         // bridges added (three layers when > 0)
  int cuts = 0;                            // overlap components dropped from M (three layers when > 0)
  int caps = 0;                            // complement components capped by M (three layers when > 0)
  std::vector<ChannelCandidate> strips;    // the channels and bridges cut (a subset of those asked for)
};

struct ChannelRequest {
  // Per section (a, b), per entry of its contourEdges: the label of the
  // complement region outside that edge.
  const std::vector<int>* outsideLabel[2] = {nullptr, nullptr};
  int outside = 0;          // the label of the outside: two pieces of it need no channel
  double maxLength = 2.1;   // mm, longest channel (across the overlap) or bridge (across the gap)
  // Bridges (optional): per section, per contour edge, the label of the solid
  // piece inside it; regions of `mainSolid` need no bridge to each other.
  const std::vector<int>* insideLabel[2] = {nullptr, nullptr};
  int mainSolid = 0;
};

// What prismSlab with channels compares the cut slab with: counts of the
// plain refinement (the same for every choice of channels), so that the
// caller can keep them from channelCandidates instead of it being rebuilt.
struct PlainRefinementCounts {
  bool known = false;
  int gaps = 0;         // components of the complement of A n B at mid-height
  int pieces = 0;       // pieces of the plain slab
  long long euler = 0;  // its Euler characteristic
};

// The candidates of one slab: per pair of complement pieces with different
// labels (not both the outside) bordering the same component of the overlap,
// the shortest segment across it; shortest first.  The caller chooses among
// them (over the whole stack, so that no channel closes a loop).  `drops`:
// points inside overlap components already left out of M (tunnel cuts).
// When there are candidates, from the same refinement (with the drops):
// `counts` for prismSlab, and, without drops, `plainSlab` =
// prismSlab(a, b, firstNewId), the slab without channels.
std::vector<ChannelCandidate> channelCandidates(const PrismSection& a, const PrismSection& b,
                                               const ChannelRequest& request,
                                               const std::vector<Eigen::Vector2d>* drops = nullptr,
                                               PlainRefinementCounts* counts = nullptr,
                                               Result<PrismSlab>* plainSlab = nullptr, int firstNewId = 0);

// Tunnel cuts are the third kind of change to M: a whole component of the
// overlap A n B left out of it, so that the region of A and the region of B
// it joined are no longer joined through it (between them, at the thirds,
// the surface runs as two horizontal faces).  Where the overlap graph of the
// whole stack has a cycle (a tunnel, which a genus-0 object does not have:
// one of its links is an oblique sulcus seen as overlap) the caller drops
// the weakest link of each (reconstruct_from_contours.cpp).
//
// The section's regions (solid pieces of its plane, holes included): per
// entry of contourEdges the index of the region inside it, numbered by first
// triangle.
std::vector<int> sectionRegions(const PrismSection& s);

// One component of A n B: the regions it joins (labels per contour edge, as
// sectionRegions numbers them, offset by the caller), its area, a point
// strictly inside it, and whether it is a disk (one boundary cycle, Euler
// characteristic 1): dropping a disk changes no piece of the complement, so
// it removes exactly one tunnel or splits one piece of the slab.  From the
// arrangement of the two sections' contours alone (their internal triangles
// do not change the overlap), which is cheap.
struct OverlapLink {
  int regionA = 0, regionB = 0;
  double area = 0.0;  // mm^2
  Eigen::Vector2d inside = Eigen::Vector2d::Zero();
  bool disk = false;
};
// With `complement`, the same for the complement: the components of the
// faces outside both sections (the unbounded one too, never a disk, its
// area that of its finite faces), and the labels are per contour edge the
// complement region outside it.
std::vector<OverlapLink> overlapLinks(const PrismSection& a, const PrismSection& b, const std::vector<int>& regionA,
                                      const std::vector<int>& regionB, bool complement = false);

// Errors: a degenerate column (zero-volume tetrahedron), which happens only
// for a degenerate section triangle or coincident planes.  With `channels`
// (strips of `halfWidth` mm around the candidates' segments) the slab has
// three layers; unless each channel joins exactly two complement pieces and
// each bridge two solid pieces (counted, and the slab's Euler characteristic
// falling by one per strip), with M pinched nowhere and meeting each
// section's solid in one fan at every vertex, it is the plain two-layer slab
// (channels == 0).  With `drops` (points inside disk components of A n B,
// see OverlapLink) those components are left out of M as well; each must
// change no complement piece, raise the Euler characteristic by one and
// split at most one slab piece.  When channels and drops together fail
// those checks, a few of the longest strips are left out, then the drops
// alone are tried before the plain slab.  With known `plain` counts (from
// channelCandidates, of the refinement with the drops) the plain refinement
// is not built, and where the channels are rejected the result is an error
// instead (the caller's slab already has the drops).
//
// Complement caps are the dual of the drops, and travel with them: a point
// of `drops` outside both sections names a component of the complement at
// mid-height that M covers (with a ring of one section's faces around it),
// a lid over a section's hole that makes it a pit (complement_caps.cpp).
// Each must join no pieces and raise the Euler characteristic by one.
Result<PrismSlab> prismSlab(const PrismSection& a, const PrismSection& b, int firstNewId,
                            const std::vector<ChannelCandidate>* channels = nullptr, double halfWidth = 0.05,
                            const std::vector<Eigen::Vector2d>* drops = nullptr,
                            const PlainRefinementCounts* plain = nullptr);

}  // namespace bf
