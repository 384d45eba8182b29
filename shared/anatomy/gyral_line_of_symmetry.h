// The gyral line of symmetry (thesis V-D, VI-B): the crest that runs along a
// gyrus from one end to the other and splits it into two slopes, traced on
// the white surface as the set of points geodesically equidistant from the
// gyrus's two sides (the zero set of d_A - d_B, distances by the heat
// method).  On a surface of revolution whose gyri lie between two fundus
// circles, the meridians are geodesics and the fold is symmetric in arc
// length, so equidistance from the two circles is the crest circle exactly
// (a harmonic 0/1 interpolant between them is not).
//
// Where the thesis goes from coarse to fine (a very smooth tensor fit finds
// the crest, the detailed fit places it), this goes from the border to the
// crest in two passes on the same mesh:
//  1. coarse: the two ends of the gyrus (gyralEnds).  A double sweep of
//     geodesic distance over the gyrus's core, the vertices deeper (from the
//     border) than the median depth, finds the extremities c1, c2 of its body
//     along its long axis, whatever its curvature; each end is the border
//     point beyond its extremity as seen from the other, the maximum of
//     d(c2) - d(c1) over the border.  (The double sweep over the border itself
//     finds the tips of whatever narrow appendage the labelling left: on a
//     fold with a 2 mm wide strip of label running 40 mm down a fundus, an
//     end at the strip's tip and the line down the strip.)  The ends split the
//     border into two sides, and the zero set of d_A - d_B is the crest
//     between them.  Where a gyrus ends in a cut across it (an atlas border,
//     the medial wedge), the ends can be corners of the cut, and near the
//     ends this first line runs diagonally into a corner.
//  2. fine: from the first line's point q one gyral width in from each end,
//     each side has a foot: the foot of the geodesic perpendicular from q
//     (the minimum of the distance from q along the side, fitted over a few
//     mm of it, searched from where the cross-section plane through q meets
//     the side; the plane alone tilts with a line that bends, and the two
//     feet then land at different places along the gyrus).  Each side is kept
//     from its foot on towards the end as far as it goes along the gyrus (to
//     the corner where it turns into the cap by more than 45 degrees, at most
//     2 trims); the caps past that belong to neither side.  The zero set of
//     d_A' - d_B' is the crest up to the caps and, in a cap, the geodesic
//     bisector of the sides' last points: it leaves through the middle of the
//     cap instead of a corner.  Then once more from the new line's points 0.4
//     width from its ends.  Without keeping the sides past the feet, the
//     bisector of the feet runs from the feet to the end, and where the crest
//     is not a geodesic (near the poles of a surface of revolution) it leaves
//     the crest by about k_g l^2 / 2 over its length l (4-7 mm at the ends of
//     the phantom's polar bands).  A rounded end is unchanged.
// A gyrus shorter than (2 trims + 0.5) widths keeps the coarse line.
//
// Every distance here spans up to the whole gyrus (the double sweep: 100-160
// mm on Colin27), so the heat method's far field must hold; on a white
// surface reconstructed from sections (8 % of the cotangent weights negative)
// it holds only with HeatGeodesicsOptions::monotoneHeat (heat_geodesics.h):
// with the plain cotangent heat step the distance 100 mm away came out 0.15 of
// the edge-path length, the farthest pairs were neighbours and the lines
// snaked (median chord / length 0.38 over Colin27's gyri).
//
// On Colin27 the line is nearly as straight as the white surface lets it
// be: its length (resampled every 3 mm) is a median 1.14 times (30 of 39
// gyri <= 1.25, at most 1.52) that of the shortest path on the gyrus between
// its ends, which itself is 1.0-1.7 times their chord (the line runs down and
// up the secondary folds across the crest).  The ribs measure bends on a
// smoothed copy (gyral_ribs.h).
#pragma once

#include <array>
#include <vector>

#include "anatomy/gyral_region.h"
#include "anatomy/surface_point.h"
#include "core/result.h"
#include "surfaces/heat_geodesics.h"

namespace bf {

struct GyralLinesOptions {
  // A rib is cut where the line of symmetry turns by more than this over the
  // window (gyral_ribs.h).
  double bendThresholdDeg = 30;
  // Arc length of the line of symmetry over which its turning is measured,
  // half before and half after the point: the larger of bendWindowMm and
  // bendWindowWidths gyral widths (GyralSymmetry::widthMm; 25-35 mm on
  // Colin27's white surface, banks included), so that the zig-zag of a line
  // traced on mesh edges and the wiggles of the crest within the gyrus's own
  // width do not count as bends.
  double bendWindowMm = 16, bendWindowWidths = 1.0;
  // The bends are measured on a copy of the gyrus diffused over this many
  // gyral widths with its border kept (a membrane over the fundi and cuts;
  // surface_diffusion.h, gyral_ribs.h); 0: on the surface itself.
  double ribSmoothingWidths = 1.0;
  // Step 2 above: the feet are taken this many gyral widths from each end (first, second pass).
  double endTrimWidths = 1.0, finalTrimWidths = 0.4;
  // The ends are sought from the core of the gyrus: the vertices deeper (from
  // the border) than this fraction of the median depth (gyralEnds).
  double coreDepthFraction = 1.0;
  HeatGeodesicsOptions heat;
};

struct GyralSymmetry {
  std::vector<SurfacePoint> line;  // region-local vertex ids, end to end, from the end nearer farthestPair[0]
  std::array<int, 2> farthestPair{{-1, -1}};  // border vertices (local) of the double sweep
  // Feet of step 2, local vertex ids: feet[end][side] (end 0 = line's start, side 0 = A);
  // -1 when not refined.
  std::array<std::array<int, 2>, 2> feet{{{{-1, -1}}, {{-1, -1}}}};
  double widthMm = 0;   // median over the line of d_A + d_B (coarse pass): the gyrus's width across its crest
  double lengthMm = 0;  // length of the line (region's positions)
  bool endsRefined = false;
};

// Fails when the border has fewer than 4 vertices or no zero set runs from
// border to border (message names the gyrus size).  Thread-safe.
// The two ends of the gyrus: indices into region.border (gyralLineOfSymmetry's step 1).
std::array<int, 2> gyralEnds(const GyralRegion& region, const HeatGeodesics& geodesics, double coreDepthFraction);

Result<GyralSymmetry> gyralLineOfSymmetry(const GyralRegion& region, const HeatGeodesics& geodesics,
                                          const GyralLinesOptions& options = {});

}  // namespace bf
