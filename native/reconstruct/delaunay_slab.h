// Pass 2 of the reconstruction from contours: the slab between two adjacent
// sections by Delaunay tetrahedra (Boissonnat 1988, "Shape reconstruction
// from planar cross sections", CVGIP 44; Boissonnat & Geiger 1993, "Three
// dimensional reconstruction of complex shapes based on the Delaunay
// triangulation", SPIE 1905; Geiger's NUAGES; thesis Chapter II-C).
//
// The 3D Delaunay triangulation of both sections' points is carved by
// Boissonnat's rule: a tetrahedron stays unless a face or edge it has in a
// section plane is external.  Regions of one section that meet nothing of
// their kind in the other (contours appearing or vanishing, holes opening or
// closing) get their internal Voronoi skeleton at mid-height, so that they
// are capped between the planes instead of coned to a far vertex; where a
// tetrahedron joins an internal part of one plane to an external part of the
// other (branching), mid-height points are inserted in rounds, so the saddle
// forms between the planes.  The decisions left to heuristics are repaired
// locally (slab_repair.h).  A slab that still has a defect, does not carry
// both sections' internal triangles, reaches farther than the spacing outside
// both sections, or whose lateral surface is not planar pieces (a tunnel or
// bubble inside one slab, which the sections cannot show) does not stand;
// the caller puts the mid-height prisms (prism_slab.h) in its place.
//
// A pure function of the two sections, so slabs are built on any thread in
// any order: the sections' points keep the ids the caller gives them
// (baseA + i, baseB + i) and the slab's own mid-height points are numbered
// from firstNewId; SlabSet::join (slab_set.h) renumbers them once.  What the
// slab decides depends on the order of its ids, never on their values.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "reconstruct/section_triangulation.h"

namespace bf {

struct DelaunaySlab {
  std::vector<Eigen::Vector3d>
      points;  // own mid-height points (u, v, w): ids firstNewId, firstNewId + 1, ...
  std::vector<std::array<int, 3>> faces;  // boundary faces of the kept tetrahedra, outward
  std::vector<std::array<int, 4>> tets;   // kept tetrahedra, positively oriented
  int internal = 0;                       // mid-height points added (skeleton and branching)
  int skeleton = 0;                       // of which from skeletons of appearing/vanishing regions
  int conflicts = 0;                      // internal-over-external tetrahedra left after the rounds
  int repaired = 0;                       // heuristic decisions flipped by the repair
  bool checked = false;                   // tetrahedra were built (false: both sections empty, or no 3D hull)
  bool stands = false;                    // checked and valid: no prisms needed
};

// Requires firstNewId above every id of both sections (baseB + B's points, baseA + A's points).
DelaunaySlab delaunaySlab(const SectionMesh& A, const SectionMesh& B, int baseA, int baseB, int firstNewId,
                          int branchingRounds);

}  // namespace bf
