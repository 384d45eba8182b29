// Root finding for the smoothing parameter p of a smoothing spline, F(p) = S,
// by Dierckx's rational interpolation (FITPACK fprati and the iteration of
// fpcurf/fpperi/fpregr): F is convex and decreasing in p, so it is modelled
// by r(p) = (u p + v) / (p + w) through three points bracketing the root.
// Dierckx 1993 sec. 5.2.4; thesis Chapter IV-D (F(p*) = S).
#pragma once

#include <functional>

namespace bf {

enum class SmoothingStatus {
  Converged,         // |F(p) - S| < tolerance * S
  MaxIterations,     // FITPACK ier = 3: the last iterate is returned
  NotMonotone,       // FITPACK ier = 2: tolerance too small, last iterate returned
};

struct SmoothingSearch {
  double p = 0.0;
  double residual = 0.0;  // F(p) of the last evaluation
  int iterations = 0;
  SmoothingStatus status = SmoothingStatus::Converged;
};

// fp0 = F(0) (least-squares polynomial), fpInf = F(inf) (least-squares spline,
// < S), pStart = FITPACK's starting value, evaluate(p) computes the smoothing
// spline for p (the caller keeps it) and returns F(p).  The last call of
// evaluate is always for the returned p.
SmoothingSearch findSmoothingParameter(double fp0, double fpInf, double s, double pStart, double tolerance,
                                       int maxIterations, const std::function<double(double)>& evaluate);

}  // namespace bf
