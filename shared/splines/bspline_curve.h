// B-spline curves (open and periodic) with coefficients in R^d, in FITPACK's
// layout (Dierckx, "Curve and Surface Fitting with Splines", 1993): a full
// knot vector t[0..n-1] and n-k-1 coefficients, each a d-vector.
// Thesis Chapter IV-B.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace bf {

struct BSplineCurve {
  int degree = 3;
  int dim = 1;
  bool periodic = false;
  std::vector<double> knots;         // n knots, FITPACK layout (periodic: extended knots as percur/clocur)
  std::vector<double> coefficients;  // (n - degree - 1) * dim, point-major: coefficient i is [i*dim, (i+1)*dim)
  double residual = 0.0;             // F: weighted sum of squared residuals of the fit
  double smoothingP = 0.0;           // p of the smoothing spline (Dierckx); +inf for a pure least-squares spline

  // Parameter domain [t_k, t_{n-k-1}].
  double domainBegin() const { return knots[degree]; }
  double domainEnd() const { return knots[knots.size() - degree - 1]; }
};

// Value (derivative = 0) or derivative of any order at parameter t (de Boor).
// Periodic curves wrap t into the domain; open curves clamp it.
Eigen::VectorXd evaluateCurve(const BSplineCurve& curve, double t, int derivative = 0);

}  // namespace bf
