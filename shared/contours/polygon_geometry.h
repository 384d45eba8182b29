// Planar polygon geometry for serial-section contours: signed area, robust
// orientation, point-in-polygon, closed-segment intersection, and a
// uniform-grid search for intersecting or too-close edges among the contours
// of one section (the simplicity test the contour reader and the smoothing
// correction share).
//
// Orientation is Shewchuk's orient2d ("Adaptive Precision Floating-Point
// Arithmetic and Fast Robust Geometric Predicates", 1997): a floating-point
// filter with his error bound, and exact expansion arithmetic when the filter
// cannot decide.  Segment intersection follows the classic orientation test
// with collinear overlaps resolved by coordinate order (O'Rourke,
// "Computational Geometry in C", 1998, §7.2).
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <vector>

#include "contours/contour_stack.h"

namespace bf {

// Sign of the determinant |b-a, c-a|: +1 when a, b, c turn counter-clockwise,
// -1 clockwise, 0 exactly collinear.  Exact for all finite doubles.
int orient2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c);

// Signed area (shoelace), > 0 for counter-clockwise polygons, in units².
double signedArea(const Contour& polygon);

// Perimeter of the closed polygon.
double perimeter(const Contour& polygon);

// Even-odd (crossing number) containment with exact predicates.  Points on
// the boundary are classified consistently (half-open rule) but arbitrarily.
bool pointInPolygon(const Eigen::Vector2d& p, const Contour& polygon);

// Closed segments [a, b] and [c, d] share at least one point.  `proper` is
// set when they cross at one interior point of both (not a touch).
bool segmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d, bool* proper = nullptr);

// Euclidean distance between closed segments [a, b] and [c, d].
double segmentDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d);

// Two edges that meet: edge e of contour c is the segment from point e to
// point (e+1) mod n.  contourA == contourB for a self-intersection; edgeA <
// edgeB then.  `crossing` is true for a proper crossing, false for a touch,
// collinear overlap or (with a tolerance) a near contact.
struct EdgeConflict {
  int contourA = 0, edgeA = 0;
  int contourB = 0, edgeB = 0;
  bool crossing = false;
};

struct ConflictSearchOptions {
  // 0: report edges that share a point (exact).  > 0: also report edges of
  // different contours, or non-adjacent edges of one contour, closer than this.
  double tolerance = 0.0;
  // Stop after this many conflicts (0 = all).
  size_t maxConflicts = 1;
  // Optional per-contour flag: pairs of edges whose contours are both flagged
  // are checked exactly (tolerance 0) — used for raw iso-lines, which are
  // disjoint by construction but may legitimately come closer than the tolerance.
  const std::vector<bool>* exactOnly = nullptr;
};

// All (up to maxConflicts) pairs of edges that meet among `contours`:
// non-adjacent edges of one contour that share a point, adjacent edges that
// fold back onto each other, edges of different contours that share a point
// (or are closer than the tolerance).  Contours must have no repeated
// consecutive points.  Uniform-grid bucketing keeps this near O(total edges).
// Conflicts are reported ordered by (contourA, edgeA, contourB, edgeB).
std::vector<EdgeConflict> findEdgeConflicts(const std::vector<Contour>& contours,
                                            const ConflictSearchOptions& options = {});

}  // namespace bf
