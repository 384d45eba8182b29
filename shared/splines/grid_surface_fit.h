// Smoothing tensor-product spline on a rectangular grid after Dierckx's
// FITPACK regrid/fpregr/fpgrre, for values in R^d (d = 1: regrid itself;
// d > 1: every coordinate on common knots with the residual summed over the
// coordinates, the parametric form parsur/fppasu/fpgrpa, optionally periodic
// in u and/or v like parsur's ipar).
// Thesis Chapter IV-D (F(p) = S on a rectangular grid) and IV-C (S' = S/A_R).
#pragma once

#include <vector>

#include "core/result.h"
#include "splines/bspline_surface.h"

namespace bf {

struct GridSurfaceFitOptions {
  int degreeU = 3, degreeV = 3;
  double smoothing = 0.0;           // S >= 0 (0 = interpolation), or S' when relative
  bool relativeSmoothing = false;   // thesis IV-C: S = S' * A_R (approximate area of the data grid)
  // parsur's ipar: periodic in u (v) with period u.back() - u.front(); the
  // last grid line must repeat the first (it closes the surface and, as in
  // FITPACK, adds nothing to F).
  bool periodicU = false, periodicV = false;
};

// Fit values at the grid (u[i], v[j]), i < nu, j < nv, both strictly
// increasing: values has nu * nv * dim numbers, u-major
// (values[((i * nv) + j) * dim + d]).  Fails (with the reason) on a grid
// smaller than degree + 1 lines, non-increasing or non-finite parameters or
// values, S < 0, or a periodic direction whose closing line differs from
// its first line.
Result<BSplineSurface> fitGridSurface(const std::vector<double>& u, const std::vector<double>& v,
                                      const std::vector<double>& values, int dim, const GridSurfaceFitOptions& options);

// FITPACK's smoothing spline on fixed, given interior knots (open in both
// directions; periodic options are refused): the spline on those knots that
// solves F(p) = S, p in (0, inf), by the same p iteration as fitGridSurface
// (regrid's, Dierckx 1993 sec. 5.2.4).  F(inf) = the least-squares residual
// on the knots, F(0) = fp0, the least-squares polynomial's.
//  - F(inf) >= S (within 0.001 S, regrid's tolerance), or no interior knots:
//    the least-squares spline, the closest the knots allow (p = +inf).
//  - fp0 <= S: the least-squares polynomial (the p -> 0 limit), written on
//    the given knots by knot insertion (p = 0, residual = fp0).
//  - otherwise the smoothing spline with |F(p) - S| < 0.001 S.
// The knots come back unchanged: the result's interior knots are exactly
// interiorKnotsU / V, so neighbouring fits can share them.  Each list must be
// finite, strictly increasing, strictly inside (x.front(), x.back()), hold at
// most (grid lines - degree - 1) knots and satisfy Schoenberg-Whitney on the
// grid (FITPACK fpchec), else the call fails naming the direction and knot.
Result<BSplineSurface> fitGridSurfaceOnKnots(const std::vector<double>& u, const std::vector<double>& v,
                                             const std::vector<double>& values, int dim,
                                             const GridSurfaceFitOptions& options,
                                             const std::vector<double>& interiorKnotsU,
                                             const std::vector<double>& interiorKnotsV);

// A_R of thesis Chapter IV-C: sum over grid cells of |P(i+1,j)-P(i,j)| x
// |P(i,j+1)-P(i,j)| (cross product norm), with P = (u, v, z) for d = 1 and
// P = the data point for d = 3.  Other d: the parameter-rectangle area.
double approximateGridArea(const std::vector<double>& u, const std::vector<double>& v,
                           const std::vector<double>& values, int dim);

}  // namespace bf
