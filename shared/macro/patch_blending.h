// Blending of independently fitted bicubic patches of a quadrilateral layout
// into one GC^1 surface (macro elements, issue 15): thesis "Finite Element
// Decomposition of the Human Neocortex", Chapter IV-E, the cubic Hermite
// blend B = H1 C1 + H2 C2 + H3 T1 + H4 T2, written in the patches' own
// B-spline basis instead of as a separate blending strip.  Along a shared
// side the two patches get one common boundary curve C and opposite cross
// tangents T (the Hermite data of the seam), so their tangent planes agree.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <vector>

#include "core/result.h"
#include "splines/bspline_surface.h"

namespace bf {

// How M quadrilateral patches meet.  Each patch is an open bicubic
// BSplineSurface over [0,1]^2 with dim 3 and u x v pointing outward; its
// corners are 0 = S(0,0), 1 = S(1,0), 2 = S(1,1), 3 = S(0,1), and side i runs
// from corner i to corner (i+1)%4: side 0 is v = 0 (u 0->1), side 1 is u = 1
// (v 0->1), side 2 is v = 1 (u 1->0), side 3 is u = 0 (v 1->0).
struct PatchLayout {
  // Per patch, per side i: the patch across side i and the side index j it
  // has there, or -1 / -1 on the border.  If A's side i is B's side j then
  // A's corner i is B's corner (j+1)%4 and A's corner i+1 is B's corner j
  // (the two walk the shared side in opposite directions), and the knot
  // vector of A along side i, mirrored (tau -> 1 - tau), equals B's along
  // side j.
  std::vector<std::array<int, 4>> neighbour, neighbourSide;
  // Per patch, per corner i: the id of the layout corner (shared by all
  // patches meeting there), an index into cornerPositions (mm).
  std::vector<std::array<int, 4>> corner;
  std::vector<Eigen::Vector3d> cornerPositions;
};

// Blend the patches in place (only coefficients change, knots stay):
//  1. every patch corner coefficient := its layout corner position;
//  2. along each shared side the two boundary coefficient rows := their mean
//     (one boundary curve; border sides keep theirs);
//  3. the second rows so that the two cross-boundary derivatives are exactly
//     opposite, T_A = -T_B = (T_A - T_B) / 2 in each patch's own parameters
//     (the derivative, not the coefficient step, is averaged, so patches
//     with different knot spacing across the side keep sensible magnitudes);
//  4. the corner-adjacent 2x2 blocks (edge and twist coefficients) from the
//     conditions of all seams meeting at the corner, see below.
// Exact (normals equal up to rounding along the whole side): every side
// whose two corners are regular: four patches meeting inside the layout, or
// at most two on the border.  There the seam conditions at the corner
// (opposite edge derivatives, opposite twists) have a common solution, their
// mean, which is used.  At any other corner (valence 3, 5, ... inside, 3 or
// more on the border) bicubics have none (vertex enclosure); there
//  - exact: the corner point itself (edge derivatives put in the patches'
//    mean tangent plane), first order along each seam leaving it (one second
//    fundamental form, fitted to the patches, for all twists and boundary
//    curvatures), and the seam beyond five knot intervals from the corner;
//  - approximate: the first five knot intervals, where the patches keep a
//    tapered share of their cross derivative along the boundary tangent
//    (GC^1 only as far as the boundary tangent is constant over a B-spline's
//    support; at most 0.6 to 0.7 degrees measured on 50-degree sphere
//    patches with six knot intervals, see the tests) instead of being forced
//    opposite.
// The irregular corners' boundary curvature fix needs 6 coefficients along
// the side (fewer: that step is skipped and the first order is approximate).
// Fails, changing nothing, on an inconsistent layout (neighbour relation not
// symmetric, corner ids not matching across a side, mirrored knots differing
// by more than 1e-12, a corner id out of range) or a patch that is not an
// open dim-3 bicubic over [0,1]^2 with at least 4 coefficients per direction;
// the message names the patch and side.
[[nodiscard]] Status blendPatches(std::vector<BSplineSurface>& patches, const PatchLayout& layout);

// Seam quality: every shared side once, at samplesPerSide parameters t in
// [0, 1], A evaluated at its side parameter and B at the mirrored one:
// the point gap (mm) and the angle between the unit normals su x sv.
struct SeamStats {
  double gapMaxMm = 0.0, angleP95Deg = 0.0, angleMaxDeg = 0.0;
  int samples = 0;
};
SeamStats measureSeams(const std::vector<BSplineSurface>& patches, const PatchLayout& layout,
                       int samplesPerSide = 33);

}  // namespace bf
