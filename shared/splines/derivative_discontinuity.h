// Jumps of the k-th derivative of the B-splines at the interior knots: the
// rows of the smoothing matrix B of Dierckx's smoothing spline (FITPACK
// fpdisc).  Dierckx 1993 sec. 5.2.2; thesis Chapter IV-C (a_{i,q}, b_{j,r}).
#pragma once

#include <cstddef>
#include <vector>

namespace bf {

// For knots t (n knots, degree k): (n - 2k - 2) rows of k + 2 numbers; row r
// holds the scaled jumps of B-splines r..r+k+1 at the interior knot t[k+1+r].
// The scale (interval count / domain length)^k matches FITPACK, which makes
// p comparable between fits.
std::vector<double> derivativeJumps(const std::vector<double>& t, int k);

}  // namespace bf
