// Gyral ribs (thesis V-D, VI-B): cuts across a gyrus, from border to border,
// at the sharp bends of its line of symmetry, so that the macro-element stage
// can split a long curved gyrus into nearly straight segments.
//
// Bend: the turning of the line of symmetry at arc length s is the angle
// between its tangents at s - w/2 and s + w/2 (each a chord over w/4), both
// projected onto the plane normal to the mean of the surface normals along
// the line over the window (a single vertex normal of a terraced surface can
// lie nearly along the line); on a plane it is the full turn of any bend
// that lies within the window.  w is the larger of bendWindowMm and
// bendWindowWidths gyral widths: a bend of the gyrus, not a wiggle of its
// crest within its own width.  Multi-resolution as in the thesis (VI-B: the
// sectional curves are cut where the medial axis bends sharply, seen on a
// very smooth fit): the turning is that of the line on a coarse copy of the
// gyrus, its vertex positions diffused (surface_diffusion.h) over
// ribSmoothingWidths gyral widths with the border kept: a smooth membrane
// over the fundi and cuts, in which the secondary folds that the line runs
// down and up again are flattened (on a fold's wall the line's tangent lies
// nearly along the mean normal and its projection points anywhere: 180-degree
// "bends" of a straight gyrus).  A flat gyrus is its own membrane.  The copy
// has the same connectivity, so the line's points carry over; arc lengths are
// reported on the surface.  A rib is cut at each local maximum of the turning
// above bendThresholdDeg and above the line's median turning by a third of it
// (a bend stands out of the line's own curving: a band about a pole turns
// evenly and has none), at the middle of its plateau (a bend sharper than the
// window turns the line by its full angle wherever the window spans it), no
// two within w of each other, none within w/2 + w/8 of an end.
//
// A gyrus whose line of symmetry would run from a neighbouring gyrus back to
// the same one (both ends on one sulcal boundary) is a dome, a polar cap whose
// crest is a point: no line and no ribs.
//
// Cut: the level set through the bend point of the along-gyrus coordinate
// u = d(x1) - d(x2), x1, x2 the line's ends (heat-method distances).  Where
// the geodesics to the two ends run along the gyrus, grad u is the line's
// tangent, so the cut crosses the line at a right angle; at a corner with two
// straight arms it is the corner's bisector.
//
// gyralLines() runs the whole of it for one gyrus of a labelled surface.
#pragma once

#include <array>
#include <vector>

#include "anatomy/gyral_line_of_symmetry.h"
#include "anatomy/gyral_region.h"
#include "anatomy/surface_point.h"
#include "core/result.h"
#include "surfaces/heat_geodesics.h"
#include "surfaces/mesh_adjacency.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct GyralRibLine {
  std::vector<SurfacePoint> line;  // border to border; starts on the left of the line of symmetry (seen from outside)
  double bendDeg = 0;              // turning of the line of symmetry at the rib (unsigned)
  double atMm = 0;                 // arc length along the line of symmetry where the rib crosses it
  Eigen::Vector3d at = Eigen::Vector3d::Zero();  // that point
};

// Ribs of the line of symmetry `symmetry` (region-local ids, end to end), in
// order along it.  `coarse`: when given, a smoothed copy of `region` (same
// connectivity) on which the bends are measured; the cuts are on `region`.
// `widthMm`: the gyrus's width (GyralSymmetry::widthMm), for the window.
// Thread-safe.
Result<std::vector<GyralRibLine>> gyralRibs(const GyralRegion& region, const HeatGeodesics& geodesics,
                                            const std::vector<SurfacePoint>& symmetry,
                                            const GyralLinesOptions& options = {},
                                            const GyralRegion* coarse = nullptr, double widthMm = 0);

// The turning (signed, degrees, positive = to the left seen from outside) of
// a line on the region at arc lengths w/2, w/2 + step, ... , length - w/2.
struct TurningProfile {
  std::vector<double> atMm, turningDeg;
};
TurningProfile turningProfile(const GyralRegion& region, const std::vector<SurfacePoint>& line, double windowMm,
                              double stepMm);

struct GyralLines {
  std::vector<SurfacePoint> symmetry;  // the surface's vertex ids; end to end
  std::vector<GyralRibLine> ribs;      // the surface's vertex ids; in order along the line of symmetry
  double widthMm = 0, lengthMm = 0;    // see GyralSymmetry
  bool endsRefined = false;
  bool dome = false;  // both ends on one neighbour: no line, no ribs (widthMm, lengthMm still set)
  std::array<int, 2> farthestPair{{-1, -1}};  // the surface's vertex ids: the double sweep's border pair
  int regionVertices = 0, holeCount = 0, islandVertices = 0;  // see GyralRegion
};

// The line of symmetry and the ribs of gyrus `gyrus` of `mesh` (the white
// surface).  `labels`: per-vertex gyrus id (0 = non-neocortex); the gyrus is a
// topological disk (when it is several pieces, the largest is used).  `depth`:
// per-vertex sulcal depth, mm (#V or empty); accepted for the interface and
// not used.  Thread-safe: one call per gyrus may run on every thread.
Result<GyralLines> gyralLines(const TriangleMesh& mesh, const MeshAdjacency& adjacency, const std::vector<int>& labels,
                              int gyrus, const std::vector<double>& depth, const GyralLinesOptions& options = {});

}  // namespace bf
