// Knot placement for Dierckx's smoothing splines: FITPACK fpknot (one knot in
// the interval of largest residual, at its middle data point), the
// interpolation knot sets of fpcurf/fpperi/fpgrre, and the open/periodic
// extension of the interior knots.  Dierckx 1993 sec. 5.2.1 and 6.1.
#include "splines/knot_placement.h"

namespace bf {

bool addKnotAtLargestResidual(const std::vector<double>& x, KnotIntervals& state) {
  const int nrint = static_cast<int>(state.dataCount.size());
  double fpmax = 0.0;
  int number = -1, maxpt = 0, maxbeg = 0;
  // Data point index just before the first point of the current interval.
  int begin = 0;
  for (int j = 0; j < nrint; ++j) {
    const int count = state.dataCount[j];
    // Strictly larger: the first of equal maxima wins, as in FITPACK.
    if (count != 0 && state.residual[j] > fpmax) {
      fpmax = state.residual[j];
      number = j;
      maxpt = count;
      maxbeg = begin;
    }
    begin += count + 1;
  }
  if (number < 0) return false;
  const int half = maxpt / 2 + 1;
  const double knot = x[maxbeg + half];
  state.interior.insert(state.interior.begin() + number, knot);
  const int left = half - 1, right = maxpt - half;
  state.dataCount[number] = left;
  state.dataCount.insert(state.dataCount.begin() + number + 1, right);
  state.residual[number] = fpmax * left / maxpt;
  state.residual.insert(state.residual.begin() + number + 1, fpmax * right / maxpt);
  return true;
}

std::vector<double> interpolationKnots(const std::vector<double>& x, int k, bool periodic) {
  const int m = static_cast<int>(x.size());
  std::vector<double> knots;
  if (periodic) {
    for (int i = 1; i <= m - 2; ++i) knots.push_back(k % 2 == 1 ? x[i] : 0.5 * (x[i] + x[i - 1]));
    return knots;
  }
  const int count = m - k - 1, shift = k / 2 + 1;
  for (int l = 0; l < count; ++l)
    knots.push_back(k % 2 == 1 ? x[shift + l] : 0.5 * (x[shift + l] + x[shift + l - 1]));
  return knots;
}

std::vector<double> fullKnotVector(const std::vector<double>& interior, int k, double xb, double xe, bool periodic) {
  const int g = static_cast<int>(interior.size());
  const int n = g + 2 * k + 2;
  std::vector<double> t(n);
  t[k] = xb;
  t[n - k - 1] = xe;
  for (int i = 0; i < g; ++i) t[k + 1 + i] = interior[i];
  if (periodic) {
    const double per = xe - xb;
    for (int j = 1; j <= k; ++j) {
      t[n - k - 1 + j] = t[k + j] + per;
      t[k - j] = t[n - k - 1 - j] - per;
    }
  } else {
    for (int j = 0; j < k; ++j) {
      t[j] = xb;
      t[n - 1 - j] = xe;
    }
  }
  return t;
}

}  // namespace bf
