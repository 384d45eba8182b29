// The slabs of a reconstruction from contours in one numbering of vertices.
// Each section's points have global ids from base[k]; a slab is built with
// its own mid-height points numbered from a local first id (delaunay_slab.h,
// prism_slab.h), and join appends them after every point so far, renumbering
// the slab's faces and tetrahedra once.  Joined in slab order, the ids are
// those of a sequential run whatever thread built which slab.  The passes
// after the slabs (tunnel cuts, complement loops, sulcal channels) read the
// set and replace whole slabs by rebuilt prisms through join as well.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "reconstruct/prism_slab.h"
#include "reconstruct/section_triangulation.h"

namespace bf {

struct SlabOutput {
  std::vector<std::array<int, 3>> faces;  // global ids, outward; includes both sections' internal triangles
  std::vector<std::array<int, 4>> tets;   // global ids
  bool prism = false;                     // mid-height prisms rather than Delaunay tetrahedra
  std::vector<ChannelCandidate> strips;   // the channels and bridges cut into its prisms
};

struct SlabSet {
  std::vector<SectionMesh> sections;
  std::vector<int> base;                  // per section: the global id of its local point 0
  std::vector<Eigen::Vector3d> position;  // per global id: (u, v, offset) of the section frame, mm
  std::vector<int> section;               // per global id: its section, -1 for a mid-height point
  std::vector<SlabOutput> slabs;          // slab k lies between sections k and k + 1
  std::vector<std::vector<Eigen::Vector2d>>
      drops;          // per slab: the overlap components its tunnel cuts left out
  int converted = 0;  // Delaunay slabs rebuilt as prisms by the later passes

  int sectionCount() const { return static_cast<int>(sections.size()); }
  // Appends section k's points (sections are added in order, before any slab).
  void addSection(SectionMesh&& mesh);
  // `faces` and `tets` number `points` from firstNewId on (above every id so
  // far): the points are appended as mid-height points and the ids moved there.
  void join(std::vector<std::array<int, 3>>& faces, std::vector<std::array<int, 4>>& tets,
            const std::vector<Eigen::Vector3d>& points, int firstNewId);
  // Slab k becomes `prism`, built with its own points numbered from firstNewId.
  void install(int k, PrismSlab& prism, int firstNewId);
  PrismSection prismSection(int k) const { return sections[k].prismSection(base[k]); }
  // Per face: whether it cancels against another (an inner section plane's
  // internal triangle, once from the slab below and once from the slab above).
  std::vector<char> cancelledFaces(const std::vector<std::array<int, 3>>& faces) const;
};

}  // namespace bf
