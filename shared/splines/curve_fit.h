// Smoothing spline curve fits following Dierckx's FITPACK: curfit (open),
// percur (periodic), and their parametric forms parcur/clocur for d > 1.
// Thesis Chapter IV-C/IV-D: knots are added until the least-squares spline
// reaches F <= S, then the smoothing parameter p is found with F(p) = S by
// Dierckx's rational iteration.
#pragma once

#include <vector>

#include "core/result.h"
#include "splines/bspline_curve.h"

namespace bf {

struct CurveFitOptions {
  int degree = 3;
  bool periodic = false;  // percur/clocur: data period = t.back() - t.front(); the last point closes the curve
  double smoothing = 0.0; // S >= 0 (0 = interpolation)
};

// Fit m data points `values` (m * dim numbers, point-major) at strictly
// increasing parameters t (m numbers) with weights w (m numbers, or empty for
// all 1).  For periodic fits the last point is taken to coincide with the
// first (as in FITPACK, its value is not used beyond closing the period).
Result<BSplineCurve> fitCurve(const std::vector<double>& t, const std::vector<double>& values, int dim,
                              const std::vector<double>& w, const CurveFitOptions& options);

// L of S' = S / L: the length of the data polyline, of the graph (t, y) when
// dim = 1 (the CLI's and the WASM binding's --relative-smoothing).
double dataPolylineLength(const std::vector<double>& t, const std::vector<double>& values, int dim);

}  // namespace bf
