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

// A_R of thesis Chapter IV-C: sum over grid cells of |P(i+1,j)-P(i,j)| x
// |P(i,j+1)-P(i,j)| (cross product norm), with P = (u, v, z) for d = 1 and
// P = the data point for d = 3.  Other d: the parameter-rectangle area.
double approximateGridArea(const std::vector<double>& u, const std::vector<double>& v,
                           const std::vector<double>& values, int dim);

}  // namespace bf
