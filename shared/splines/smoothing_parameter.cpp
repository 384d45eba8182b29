// Smoothing parameter iteration F(p) = S (Dierckx 1993 sec. 5.2.4; FITPACK
// fprati and the p-loop of fpcurf, fpperi, fpclos, fpregr, fppara).  The step
// rules (factor 0.04 when a bracket is missing, the 0.1/0.9 safeguards) are
// Dierckx's, so that p and hence the fitted coefficients agree with FITPACK.
#include "splines/smoothing_parameter.h"

#include <cmath>

namespace bf {
namespace {

// Zero of the rational function through (p1,f1), (p2,f2), (p3,f3); p3 <= 0
// stands for p3 = infinity.  Then the bracket is narrowed with (p2,f2).
double rationalZero(double& p1, double& f1, double p2, double f2, double& p3, double& f3) {
  double p;
  if (p3 > 0.0) {
    const double h1 = f1 * (f2 - f3), h2 = f2 * (f3 - f1), h3 = f3 * (f1 - f2);
    p = -(p1 * p2 * h3 + p2 * p3 * h1 + p3 * p1 * h2) / (p1 * h1 + p2 * h2 + p3 * h3);
  } else {
    p = (p1 * (f1 - f3) * f2 - p2 * (f2 - f3) * f1) / ((f1 - f2) * f3);
  }
  if (f2 < 0.0) {
    p3 = p2;
    f3 = f2;
  } else {
    p1 = p2;
    f1 = f2;
  }
  return p;
}

}  // namespace

SmoothingSearch findSmoothingParameter(double fp0, double fpInf, double s, double pStart, double tolerance,
                                       int maxIterations, const std::function<double(double)>& evaluate) {
  constexpr double kShrink = 0.04, kNear = 0.1, kFar = 0.9;
  const double acc = tolerance * s;
  double p1 = 0.0, f1 = fp0 - s;
  double p3 = -1.0, f3 = fpInf - s;
  double p = pStart;
  bool ich1 = false, ich3 = false;
  SmoothingSearch out;
  for (int iter = 1; iter <= maxIterations; ++iter) {
    const double fp = evaluate(p);
    out.p = p;
    out.residual = fp;
    out.iterations = iter;
    const double fpms = fp - s;
    if (std::abs(fpms) < acc) {
      out.status = SmoothingStatus::Converged;
      return out;
    }
    if (iter == maxIterations) break;
    const double p2 = p, f2 = fpms;
    if (!ich3) {
      if (f2 - f3 <= acc) {
        // p was too large: F(p) is not yet above F(inf) by more than acc.
        p3 = p2;
        f3 = f2;
        p *= kShrink;
        if (p <= p1) p = p1 * kFar + p2 * kNear;
        continue;
      }
      if (f2 < 0.0) ich3 = true;
    }
    if (!ich1) {
      if (f1 - f2 <= acc) {
        // p was too small.
        p1 = p2;
        f1 = f2;
        p /= kShrink;
        if (p3 < 0.0) continue;
        if (p >= p3) p = p2 * kNear + p3 * kFar;
        continue;
      }
      if (f2 > 0.0) ich1 = true;
    }
    if (f2 >= f1 || f2 <= f3) {
      out.status = SmoothingStatus::NotMonotone;
      return out;
    }
    p = rationalZero(p1, f1, p2, f2, p3, f3);
  }
  out.status = SmoothingStatus::MaxIterations;
  return out;
}

}  // namespace bf
