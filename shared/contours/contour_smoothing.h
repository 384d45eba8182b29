// B-spline Contourer (thesis Chapter VII-B): each raw iso-line polygon is
// replaced by a periodic cubic smoothing B-spline (Dierckx's percur/clocur,
// "Curve and Surface Fitting with Splines", 1993, §6.3 and §9.1, via
// bf::fitCurve) resampled at uniform arc length; self-intersections and
// contacts that smoothing introduces are detected and corrected by refitting
// the offending contours with less smoothing.
//
// Smoothing amount.  Dierckx's rule for S is S ≈ m·σ² for m data points with
// residual standard deviation σ.  We set σ = relativeSmoothing · h, where h is
// the in-plane sample spacing of the iso-line, so S = m · (relativeSmoothing·h)².
// Since the marching-squares points are spaced ~0.7h apart, m ∝ L/h and the
// allowed RMS deviation from the raw iso-line is the same for a 2 mm contour
// and a 300 mm one: every contour gets the same visual smoothness.  The
// voxel staircase of a binary mask after trilinear interpolation has an RMS
// amplitude of roughly 0.1–0.2 h; the default 0.15 removes it while the fit
// never strays more than a fraction of a voxel, so sulci (several voxels
// wide) are kept.
#pragma once

#include <vector>

#include "contours/contour_stack.h"
#include "core/result.h"

namespace bf {

// Contour stage defaults, in one place so the CLI and the docs agree.
constexpr double kDefaultRelativeSmoothing = 0.15;
// Contours closer than this fraction of the sample spacing (or crossing)
// after smoothing count as in contact and are refitted.
constexpr double kContactToleranceCells = 0.1;
// Contours enclosing less than this many sample cells are noise (an isolated
// inside sample encloses 0.5 cell) and are dropped.
constexpr double kMinContourAreaCells = 1.0;
// Resampled contours have at least this many points.
constexpr int kMinContourPoints = 8;

struct SmoothingOptions {
  double sampleSpacing = 1.0;       // mm: spacing of the grid the raw contours came from (contact tolerance)
  double voxelSize = 1.0;           // h, mm: the unit of the allowed deviation (smallest voxel edge)
  double relativeSmoothing = kDefaultRelativeSmoothing;  // σ / voxelSize, >= 0
  double pointSpacing = 0.5;        // mm between output points (arc length)
  int minPoints = kMinContourPoints;
};

// S for one raw contour: m · (relativeSmoothing · h)².
double smoothingFor(const Contour& raw, const SmoothingOptions& options);

// Fit a periodic cubic smoothing spline to the closed polygon `raw`
// (parameter = cumulative chord length, closing point appended at t = L) with
// smoothing S and resample it at uniform arc length: N = max(minPoints,
// round(length / pointSpacing)) points, the first at the spline's start.
Result<Contour> fitAndResample(const Contour& raw, double smoothing, const SmoothingOptions& options);

struct SmoothingStats {
  int contours = 0;       // contours smoothed
  int refits = 0;         // refits with halved S after a detected intersection/contact
  int rawFallbacks = 0;   // contours left as the raw iso-line polygon (last resort or fit failure)
  int fitFailures = 0;    // fits that fitCurve rejected (counted also in rawFallbacks)
};

// Smooth all contours of one section (raw: simple, pairwise disjoint, as
// from marchingSquares).  The result has the same number of contours, in the
// same order, and is guaranteed simple, pairwise disjoint, with smoothed
// contours at least kContactToleranceCells·h apart from each other and the
// nesting (parent of each contour) of the raw contours.  Offending contours
// are refitted with S halved (8 times), then interpolated (S = 0), then
// replaced by their raw polygon.
std::vector<Contour> smoothSectionContours(const std::vector<Contour>& raw, const SmoothingOptions& options,
                                           SmoothingStats* stats = nullptr);

}  // namespace bf
