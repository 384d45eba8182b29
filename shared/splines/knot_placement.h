// Knot placement of Dierckx's smoothing-spline algorithms (FITPACK fpknot and
// the interpolation knots of curfit/percur/regrid): a new knot goes to the
// data point in the middle of the knot interval with the largest residual
// sum among intervals that still hold data.  Dierckx 1993 sec. 5.2.1;
// thesis Chapter IV-D ("knots are added until F <= S").
#pragma once

#include <vector>

namespace bf {

// The state fpknot keeps for one variable.
struct KnotIntervals {
  std::vector<double> interior;  // interior knots, increasing
  std::vector<double> residual;  // per knot interval (interior.size() + 1): residual sum
  std::vector<int> dataCount;    // per knot interval: data points strictly inside it
};

// Add one knot at a data point of x inside the interval with the largest
// residual; x[0] (and the interval boundaries) are never chosen.  Returns
// false (and changes nothing) when no interval with interior data has a
// positive residual.
bool addKnotAtLargestResidual(const std::vector<double>& x, KnotIntervals& state);

// Interior knots of the interpolating spline (FITPACK: at data points for odd
// degree, at midpoints for even degree).  Open: m - k - 1 knots; periodic:
// m - 2 knots for m points including the closing one.
std::vector<double> interpolationKnots(const std::vector<double>& x, int k, bool periodic);

// Knot vector of n = interior + 2k + 2 knots on [xb, xe]: open (k+1-fold end
// knots) or periodic (end knots continued by the period xe - xb).
std::vector<double> fullKnotVector(const std::vector<double>& interior, int k, double xb, double xe, bool periodic);

}  // namespace bf
