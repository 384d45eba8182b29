// The pial surface as the white surface pushed outward, vertex by vertex: one
// straight column per white vertex, and a pial surface with the white's
// triangles, so that white vertex i and pial vertex i are the two ends of
// column i (the anatomy stage's correspondence, thesis V-D, by construction).
//
// Why not the reconstructed pial itself: where a sulcus is fused in the MRI
// (its two banks' grey matter touching, the CSF between them thinner than a
// voxel) the segmented pial surface does not enter the sulcus; the cortex of
// both banks then ends on one cap, and any column field between the two
// surfaces (Laplace streamlines, anatomy/cortical_columns.h) folds there:
// both banks' columns end on the same pial points (Colin27: 94,626 of
// 139,150 elements folded).  The offset surface re-opens the sulcus at its
// midline, as the deformable-surface methods do (FreeSurfer's pial surface
// grown from the white, Dale, Fischl and Sereno 1999; MacDonald et al. 2000's
// ASP, coupled white/pial meshes with the same connectivity).
//
// Method, per white vertex P with direction d (below) and thickness t:
//   direction  the angle-weighted normals of the smoothed white surface
//              (Taubin-smoothed positions, same triangles), averaged over
//              their neighbours `directionSmoothing` times: the columns of
//              neighbouring vertices stay near-parallel on a surface made of
//              sections, whose own normals jump between sections.  A
//              direction that does not point out of every triangle at P is
//              blended back toward P's own normal (the prism over the triangle
//              would turn over at any thickness otherwise);
//   thickness  the least of
//              - the input pial surface along the ray P + s d (its first hit),
//              - the sulcal midline: the first s where P is no longer (nearly)
//                the white's closest point to P + s d: the distance falls
//                below s cos(a) (a the column's angle to P's normal; less a
//                tolerance), or the closest point lies half the ray's length
//                or more ahead of P: the other bank of a sulcus is nearer, or
//                the column is past a concave fold's focal point; less half
//                the gap `gapMm` kept between the banks,
//              - half the distance to where the ray would re-enter the white,
//              - maxThicknessMm;
//              at least minThicknessMm; then slope-limited, t_v <= t_u +
//              slope |P_u - P_v| over the edges (a min-plus Dijkstra pass),
//              so that a column stopped short does not leave a cliff;
//   validity   every triangular prism between a white triangle and its pial
//              image has a positive Jacobian (the level triangles at w = 1/4,
//              1/2, 3/4 and 1 keep the orientation of the corner directions):
//              the vertices of a triangle that fails shrink (t *= shrink)
//              until none does.  Intersections between distant parts (one
//              pial sheet through another, a pial sheet through the white) need
//              exact predicates, which the core does not have: the caller
//              tests them and shrinks the vertices it finds with
//              shrinkOffset (native/anatomy/pial_offset_intersections.h).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/result.h"
#include "surfaces/mesh_adjacency.h"
#include "surfaces/triangle_bvh.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct PialOffsetOptions {
  int directionSmoothing = 8;     // neighbour-averaging rounds of the normals (about 2 mm on 0.7 mm edges)
  double maxThicknessMm = 6;      // the thickest neocortex (Fischl and Dale 2000: 1-4.5 mm; margin)
  double minThicknessMm = 0.05;   // a column no thinner (where the input surfaces touch)
  double gapMm = 0.2;             // kept between the two banks of a fused sulcus
  // The midline: where the white's distance from the column falls below (cos(angle to the normal) - this) of
  // its length.
  double midlineTolerance = 0.02;
  double slope = 1;               // thickness change per mm along the surface, at most
  double shrink = 0.8;            // factor applied to the thickness of a vertex of a failing prism
  double leastThicknessMm = 0.01; // below this a failing vertex is left failing (reported)
  int maxShrinkRounds = 60;
};

// What set a vertex's thickness.
enum class OffsetLimit : uint8_t { pial, midline, white, maximum, minimum, slope };

struct PialOffset {
  std::vector<Eigen::Vector3d> directions;  // #V white vertices, unit
  std::vector<double> thicknessMm;          // #V
  std::vector<OffsetLimit> limit;           // #V, before the shrinking
  std::vector<uint8_t> shrunk;              // #V: 1 where the validity pass or the caller shrank it
  int directionsBlended = 0;                // directions blended toward the vertex normal
  int noPialHit = 0;                        // rays that met no input pial within maxThicknessMm
  int shrinkRounds = 0;
  int invalidPrisms = 0;                    // prisms still failing (at leastThicknessMm) after the rounds
  double seconds = 0;

  // The pial surface's vertices: P + t d.
  std::vector<Eigen::Vector3d> pialVertices(const std::vector<Eigen::Vector3d>& white) const;
};

// `white`: the white surface (closed, outward oriented); `smoothWhite`: its Taubin-smoothed positions (same
// triangles); `whiteTree` and `inputPialTree`: trees of the white and of the pial surface the thickness is read
// from (the reconstructed one), each nesting the white.  Fails on sizes that do not match.
Result<PialOffset> offsetPial(const TriangleMesh& white, const MeshAdjacency& adjacency,
                              const std::vector<Eigen::Vector3d>& smoothWhite, const TriangleBvh& whiteTree,
                              const TriangleBvh& inputPialTree, const PialOffsetOptions& options = {});

// The white triangles whose prism fails the validity test above (sorted).
std::vector<int> invalidPrisms(const TriangleMesh& white, const PialOffset& offset);

// Thickness of the given vertices times options.shrink (not below leastThicknessMm), then the validity pass
// again over the whole surface.  Returns the vertices whose thickness changed.
std::vector<int> shrinkOffset(const TriangleMesh& white, PialOffset& offset, const std::vector<int>& vertices,
                              const PialOffsetOptions& options = {});

}  // namespace bf
