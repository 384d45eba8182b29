// Evaluation of B-spline curves (values and derivatives of any order) by the
// B-spline basis derivatives of bspline_basis.  de Boor 1978; Dierckx 1993
// sec. 1.3 (FITPACK splev/splder); thesis Chapter IV-B.
#include "splines/bspline_curve.h"

#include <cmath>

#include "splines/bspline_basis.h"

namespace bf {

Eigen::VectorXd evaluateCurve(const BSplineCurve& curve, double t, int derivative) {
  const int k = curve.degree, dim = curve.dim;
  Eigen::VectorXd out = Eigen::VectorXd::Zero(dim);
  if (derivative < 0 || derivative > k || curve.knots.size() < static_cast<size_t>(2 * k + 2)) return out;
  const double a = curve.domainBegin(), b = curve.domainEnd();
  if (curve.periodic && b > a) {
    // Periodic: bring t into [a, b).
    t = a + std::fmod(t - a, b - a);
    if (t < a) t += b - a;
  }
  const int l = findKnotSpan(curve.knots, k, t);
  double ders[8 * 8];
  evaluateBasisDerivatives(curve.knots, k, t, l, derivative, ders);
  const double* row = ders + derivative * (k + 1);
  for (int i = 0; i <= k; ++i) {
    const double* c = &curve.coefficients[static_cast<size_t>(l - k + i) * dim];
    for (int d = 0; d < dim; ++d) out[d] += row[i] * c[d];
  }
  return out;
}

}  // namespace bf
