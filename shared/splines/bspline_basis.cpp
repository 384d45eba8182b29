// B-spline basis values and derivatives (Cox-de Boor recurrence) and Boehm's
// knot insertion.  de Boor 1978 ch. IX-X; Dierckx 1993 sec. 1.3 (the
// recurrence FITPACK's fpbspl uses); Boehm, CAD 12 (1980) 199-201.
#include "splines/bspline_basis.h"

#include <algorithm>
#include <cassert>

namespace bf {

int findKnotSpan(const std::vector<double>& t, int k, double x, int hint) {
  const int n = static_cast<int>(t.size());
  const int lo = k, hi = n - k - 2;
  if (x <= t[lo]) {
    // Several knots may coincide with the left end: take the last interval starting there.
    int l = lo;
    while (l < hi && t[l + 1] <= t[lo]) ++l;
    return l;
  }
  if (x >= t[hi + 1]) {
    int l = hi;
    while (l > lo && t[l] >= t[hi + 1]) --l;  // skip empty intervals at the right end
    return l;
  }
  int l = (hint >= lo && hint <= hi) ? hint : lo;
  // Short walks from a good hint are the common case (sorted evaluation points).
  if (t[l] <= x && x < t[l + 1]) return l;
  if (l < hi && t[l + 1] <= x && x < t[l + 2]) return l + 1;
  // Binary search for the last l with t[l] <= x.
  auto it = std::upper_bound(t.begin() + lo, t.begin() + hi + 1, x);
  l = static_cast<int>(it - t.begin()) - 1;
  return std::clamp(l, lo, hi);
}

void evaluateBasis(const std::vector<double>& t, int k, double x, int l, double* h) {
  // Build the degree-j functions from the degree-(j-1) ones in place; the
  // division is skipped on coincident knots, where the B-spline is absent.
  double previous[8];
  h[0] = 1.0;
  for (int j = 1; j <= k; ++j) {
    for (int i = 0; i < j; ++i) previous[i] = h[i];
    h[0] = 0.0;
    for (int i = 0; i < j; ++i) {
      const double right = t[l + i + 1], left = t[l + i + 1 - j];
      if (right == left) {
        h[i + 1] = 0.0;
        continue;
      }
      const double f = previous[i] / (right - left);
      h[i] += f * (right - x);
      h[i + 1] = f * (x - left);
    }
  }
}

void evaluateBasisDerivatives(const std::vector<double>& t, int k, double x, int l, int order, double* out) {
  const int k1 = k + 1;
  std::fill(out, out + (order + 1) * k1, 0.0);
  // Triangular table: values of all lower-degree B-splines on this interval
  // (ndu, as in Piegl & Tiller's A2.3), then differentiate the recurrence.
  double ndu[8][8], left[8], right[8], a[2][8];
  ndu[0][0] = 1.0;
  for (int j = 1; j <= k; ++j) {
    left[j] = x - t[l + 1 - j];
    right[j] = t[l + j] - x;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];  // knot difference (lower triangle)
      const double temp = ndu[j][r] != 0.0 ? ndu[r][j - 1] / ndu[j][r] : 0.0;
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  for (int i = 0; i <= k; ++i) out[i] = ndu[i][k];
  const int top = std::min(order, k);
  for (int r = 0; r <= k; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    for (int d = 1; d <= top; ++d) {
      double value = 0.0;
      const int rk = r - d, pk = k - d;
      if (r >= d) {
        a[s2][0] = ndu[pk + 1][rk] != 0.0 ? a[s1][0] / ndu[pk + 1][rk] : 0.0;
        value = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? d - 1 : k - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = ndu[pk + 1][rk + j] != 0.0 ? (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j] : 0.0;
        value += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][d] = ndu[pk + 1][r] != 0.0 ? -a[s1][d - 1] / ndu[pk + 1][r] : 0.0;
        value += a[s2][d] * ndu[r][pk];
      }
      out[d * k1 + r] = value;
      std::swap(s1, s2);
    }
  }
  // Multiply by k!/(k-d)!.
  double factor = k;
  for (int d = 1; d <= top; ++d) {
    for (int i = 0; i <= k; ++i) out[d * k1 + i] *= factor;
    factor *= (k - d);
  }
}

void insertKnot(std::vector<double>& t, std::vector<double>& c, int k, int dim, double x) {
  const int l = findKnotSpan(t, k, x);
  const int ncoef = static_cast<int>(c.size()) / dim;
  std::vector<double> out(static_cast<size_t>(ncoef + 1) * dim);
  // Coefficients before l-k are unchanged, after l shift by one; those in
  // between are convex combinations of their neighbours (Boehm).
  for (int i = 0; i <= ncoef; ++i) {
    for (int d = 0; d < dim; ++d) {
      double value;
      if (i <= l - k) {
        value = c[i * dim + d];
      } else if (i > l) {
        value = c[(i - 1) * dim + d];
      } else {
        const double span = t[i + k] - t[i];
        const double alpha = span > 0.0 ? (x - t[i]) / span : 0.0;
        value = alpha * c[i * dim + d] + (1.0 - alpha) * c[(i - 1) * dim + d];
      }
      out[i * dim + d] = value;
    }
  }
  t.insert(t.begin() + l + 1, x);
  c.swap(out);
}

}  // namespace bf
