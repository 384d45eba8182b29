// Discontinuity jumps of the k-th derivative of degree-k B-splines at interior
// knots (FITPACK fpdisc; Dierckx 1993 sec. 5.2.2, eq. 5.14): for B-spline
// N_j the jump at its knot t_l is (t_{j+k+1} - t_j) / prod_{i != l} (t_l - t_i)
// up to the constant factor k! that the smoothing parameter absorbs.
#include "splines/derivative_discontinuity.h"

#include <cstddef>

namespace bf {

std::vector<double> derivativeJumps(const std::vector<double>& t, int k) {
  const int n = static_cast<int>(t.size());
  const int k2 = k + 2;
  const int rows = n - 2 * k - 2;
  std::vector<double> b(static_cast<size_t>(rows > 0 ? rows : 0) * k2);
  if (rows <= 0) return b;
  const double fac = (n - 2 * k - 1) / (t[n - k - 1] - t[k]);
  for (int r = 0; r < rows; ++r) {
    const int l = k + 1 + r;  // the interior knot
    for (int j = 0; j < k2; ++j) {
      const int first = r + j;  // B-spline N_first, knots t[first .. first+k+1]
      double prod = 1.0;
      bool firstFactor = true;
      for (int i = first; i <= first + k + 1; ++i) {
        if (i == l) continue;
        // FITPACK scales k of the k+1 factors by fac.
        prod *= firstFactor ? (t[l] - t[i]) : (t[l] - t[i]) * fac;
        firstFactor = false;
      }
      b[static_cast<size_t>(r) * k2 + j] = (t[first + k + 1] - t[first]) / prod;
    }
  }
  return b;
}

}  // namespace bf
