// Pass 3 of the reconstruction from contours: the local repair of a Delaunay
// slab (delaunay_slab.h).  Boissonnat's rules keep a tetrahedron by the
// inside/outside of its faces and edges in the section planes; the
// tetrahedra they decide only heuristically (touching the planes in vertices
// or one contour edge each) can leave "non-solid" connections (Boissonnat &
// Geiger 1993: parts joined by an edge or a vertex) and other places where
// the slab's surface is not a manifold.  The repair flips only those
// heuristic decisions, never the forced ones, so containment in the sections
// is untouched, and only where the count of local defects falls, so it ends.
//
// Native only: it works on the slab's CGAL 3D triangulation, whose cell info
// carries the decisions (kKept, kSoft).
#pragma once

#include <vector>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include "reconstruct/section_triangulation.h"

namespace bf {
namespace delaunay_slab {

// Vertex info: the global id (SlabVertices); cell info: the kKept and kSoft bits below.
using Dt3 = CGAL::Delaunay_triangulation_3<
    section_triangulation::K, CGAL::Triangulation_data_structure_3<
                                  CGAL::Triangulation_vertex_base_with_info_3<int, section_triangulation::K>,
                                  CGAL::Triangulation_cell_base_with_info_3<
                                      int, section_triangulation::K,
                                      CGAL::Delaunay_triangulation_cell_base_3<section_triangulation::K>>>>;

// Cell info bits: kept in the solid; decided by a heuristic rule (may be
// toggled by the repair), as opposed to forced by a section's inside/outside.
constexpr int kKept = 1, kSoft = 2;

// The ids of one slab's vertices (vertex info): section A's points from
// baseA, B's from baseB, the slab's own mid-height points from firstNew on.
struct SlabVertices {
  const SectionMesh* A = nullptr;
  const SectionMesh* B = nullptr;
  int baseA = 0, baseB = 0, firstNew = 0;
  // 0 on A, 1 on B, -1 between the planes.
  int side(int g) const { return g >= firstNew ? -1 : g >= baseB ? 1 : 0; }
  const SectionMesh* plane(int side) const { return side == 0 ? A : side == 1 ? B : nullptr; }
  int base(int side) const { return side == 0 ? baseA : baseB; }
};

// The number of local defects of the slab's surface at v: of the boundary
// faces of kept cells around v, leaving out faces in a section plane (they
// cancel with the next slab or form the end caps), an edge off the planes in
// other than 0 or 2 faces, a contour edge not in exactly 1, another plane
// edge in any, and a link around v that is not one path (v on a section:
// from one contour neighbour to the other) or one cycle (v between the
// planes).  Zero everywhere makes the union of slabs a closed 2-manifold:
// each section vertex's two half-links join at its contour neighbours.
// `cells` receives v's finite cells.
int vertexDefects(const Dt3& dt, Dt3::Vertex_handle v, const SlabVertices& ids,
                  std::vector<Dt3::Cell_handle>& cells);

// Greedy flips of heuristic cells around each defective vertex, and of whole
// wedges of them around an edge; returns the cells toggled, `remaining`
// receives the vertices still defective.
int repairSlab(Dt3& dt, const SlabVertices& ids, std::vector<Dt3::Vertex_handle>& remaining);

// Removal of connected groups (up to 8) of kept heuristic cells around each
// vertex in `remaining`, where the group together lowers the defects; returns
// the cells toggled, `remaining` receives the vertices still defective.
int repairClusters(Dt3& dt, const SlabVertices& ids, std::vector<Dt3::Vertex_handle>& remaining);

}  // namespace delaunay_slab
}  // namespace bf
