// Closed surfaces from serial-section contours by Delaunay tetrahedra between
// adjacent sections (thesis Chapter II-C; Boissonnat 1988 "Shape reconstruction
// from planar cross sections", CVGIP 44; Boissonnat & Geiger 1993 "Three
// dimensional reconstruction of complex shapes based on the Delaunay
// triangulation", SPIE 1905; Geiger's NUAGES).  CGAL stays inside the passes'
// files (reconstruct_from_contours.cpp lists them): this header speaks plain
// structs only.
//
// What is implemented (docs/formats.md "Surfaces" repeats it):
//  1. Each section: 2D Delaunay triangulation of its contour points, made
//     conforming (a contour edge that is not Delaunay is split at its midpoint
//     until every contour edge is a Delaunay edge; the added points lie on the
//     contour edges and are reported as `steinerPoints`).  Triangles are
//     internal/external by even-odd flooding across contour edges.
//  2. Each pair of adjacent sections: 3D Delaunay triangulation of both
//     sections' points (tetrahedra T1, T2, T12).  A tetrahedron is kept when
//     none of its faces/edges lying in a section plane is external (Boissonnat's
//     rule); T12 between two contour edges is kept only when its centroid
//     projects inside one of the two sections (removes non-solid bridges).
//  3. Internal points at mid-height between the two planes: the internal
//     Voronoi skeleton (circumcentres of internal triangles) of every region
//     of one section that meets no region of the same kind in the other
//     section (contours appearing or vanishing, holes opening or closing), and,
//     in rounds, the centroid of every tetrahedron joining an internal part of
//     one plane to an external part of the other (branching 1->n, n->m, the
//     saddle between branches).  A tetrahedron touching the planes only in
//     vertices or one contour edge is kept when its centroid projects inside
//     the section on its side of mid-height (exactly at mid-height: when the
//     interpolated signed distance (d_A + d_B) / 2 is negative).
//  4. Non-solid connections and other local defects: around every vertex
//     whose slab surface is not one fan (one path between its two contour
//     neighbours, one cycle for a mid-height point) the heuristic decisions
//     (never the forced ones) are flipped greedily while that lowers the
//     defects (repairSlab).  Saddles and ears no single flip opens: around
//     each vertex still defective, connected groups of up to 8 face-adjacent
//     kept heuristic cells are removed together when that strictly lowers the
//     defects of the vertices they touch (repairClusters; removals only, so
//     that no flip bridges two objects).
//  5. Each slab is then checked: no defect left, its in-plane faces exactly
//     the two sections' internal triangles, no kept tetrahedron (centroid or
//     mid-height vertex) farther than the spacing outside both sections in
//     projection, and its lateral surface planar pieces (no tunnel or bubble
//     inside one slab).  A slab that fails is replaced by mid-height prisms
//     (prism_slab.h), valid by construction; `prismSlabs` counts them.
//  5a. With cutTunnels (the object is known to have genus 0): the regions of
//     all sections and the slabs' connections between them form a graph, a
//     cycle of which is a tunnel.  The connections of prism slabs are the
//     components of the overlap; they are kept largest first (a maximum
//     spanning forest) and a disk component that would close a cycle is left
//     out of the slab's middle layer (prism_slab.h), which then has three
//     layers.  A Delaunay slab's connections are fixed unless the prisms
//     reproduce its lateral pieces; then it may be rebuilt with such cuts.
//     A Delaunay slab whose fixed connections close a cycle becomes prisms.
//     Dually, the complement's regions (each section's holes and unbounded
//     region) and the slabs' complement pieces form a graph that must be a
//     tree too: a Delaunay slab whose complement joins close a cycle (a hole
//     ending as a pit, opened sideways into its neighbour) becomes prisms,
//     and so does one at an island the prisms join through the overlap.
//  5b. With openCavities (the object is known to have none): a surface
//     component enclosing negative volume is a cavity, a piece of the
//     complement the slabs cut off where a thin oblique sulcus's sections do
//     not overlap.  Prism slabs at its contours (and Delaunay slabs whose
//     lateral pieces and contour grouping the prisms reproduce) are rebuilt
//     with sulcal channels (prism_slab.h) to another piece of the complement,
//     shortest first, under a union-find over cavities so that no channel
//     closes a loop (which would trade the cavity for a tunnel).  Islands
//     (components but the largest with positive volume) are joined back by
//     bridges across the gap, under a union-find over the islands.
//     A cavity left at Delaunay slabs whose plain prisms differ from them
//     (a hole seen by one section, capped by tetrahedra on both sides) is
//     opened by rebuilding such a slab as prisms with its channels, kept
//     only when a recount of the whole surface has fewer cavities and no
//     more islands or genus.  Last, what is still cut off is recounted,
//     relabelled and tried slab by slab under the same guard, in rounds
//     whose reach widens to unbounded.
//     The slabs rebuilt with channels or bridges keep their tunnel cuts.
//  6. The faces of kept tetrahedra not shared by another kept tetrahedron are
//     the surface (the inner planes cancel; the first and last sections are
//     capped by their internal triangles).
// The result is checked by surfaces/surface_guarantees.h, not trusted.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "contours/contour_stack.h"
#include "core/result.h"
#include "surfaces/surface_guarantees.h"
#include "surfaces/tetrahedral_solid.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct ContourReconstruction {
  TriangleMesh surface;  // world mm, outward counter-clockwise triangles
  TetrahedralSolid solid;
  // Per surface vertex: the section it lies on, or -1 for an internal point.
  std::vector<int> vertexSection;
  // Per section, per contour: the surface vertices of the contour in order,
  // and for each, the index of the input point it is, or -1 for a Steiner
  // point inserted on the edge that ends at the next input point.
  std::vector<std::vector<std::vector<int>>> contourVertices;
  std::vector<std::vector<std::vector<int>>> contourInputPoint;
  int steinerPoints = 0;   // points added on contour edges (conforming)
  int internalPoints = 0;  // mid-height points (skeleton and branching)
  int skeletonPoints = 0;  // of which from skeletons of appearing/vanishing regions
  int unresolvedConflicts = 0;  // internal-over-external tetrahedra left after the rounds
  int repairedCells = 0;        // heuristic decisions flipped by the local manifold repair
  int prismSlabs = 0;           // slabs replaced by mid-height prisms (prism_slab.h)
  int sulcalChannels = 0;       // channels cut through prism slabs to open cavities (prism_slab.h)
  int bridges = 0;              // bridges joining islands to the rest (prism_slab.h)
  int tunnelCuts = 0;           // overlap components dropped to open tunnels (prism_slab.h)
  int complementLoopSlabs = 0;  // Delaunay slabs replaced by prisms to close a loop of the complement (step 5a)
  int islandSlabs = 0;          // Delaunay slabs replaced by prisms that join an island through the overlap (5a)
  int complementCaps = 0;       // holes capped at mid-height in prism slabs to close a loop of the complement
  // Wall-clock seconds of each step, in run order (the report's "phase_s").
  std::vector<std::pair<std::string, double>> phaseSeconds;
};

struct ReconstructionOptions {
  int branchingRounds = 8;  // rounds of mid-height point insertion
  bool prismsOnly = false;  // every slab by mid-height prisms (prism_slab.h): tests the fallback alone
  // The object is one piece without cavity (e.g. a segmented ball): a cavity
  // the slabs closed is a thin oblique gap of the complement cut apart by
  // the sections, and sulcal channels (prism_slab.h) reopen it; an island is
  // a thin oblique blade cut off, and bridges join it back.
  bool openCavities = false;
  // Longest channel or bridge of the first steps, in section spacings: a
  // sulcus at 10 degrees to the sections moves 4 spacings between two
  // (measured on Colin27's pial: reach 3 / 5 / 10 / 30 leaves 76 / 61 / 24 /
  // 0 of its 190 cavities).  Shortest first, so a long one is used only where
  // no short one joins; the last step widens it (4 times, then unbounded)
  // for what is still cut off.
  double channelReach = 30.0;
  // The object has genus 0 (a segmented ball): a cycle of the slabs'
  // connections between the sections' regions is a thin oblique sulcus the
  // sections see as overlap, and the weakest link of each is cut (step 5a).
  bool cutTunnels = false;
  // Known topology of the object (reconstructAndCheck's "solid-topology"
  // guarantee: the surface must have it); unset = unknown, not checked.
  std::optional<SolidTopology> expectedTopology;
};

// Errors: a section whose contours cannot be made conforming (edges shorter
// than 1e-9 mm), or an empty stack.  Guarantees are not checked here.
Result<ContourReconstruction> reconstructFromContours(const ContourStack& stack,
                                                      const ReconstructionOptions& options = {},
                                                      const Progress& progress = {});

}  // namespace bf
