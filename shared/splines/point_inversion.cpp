// Closest-point parameters on a B-spline surface (Piegl & Tiller 1997,
// sec. 6.1): start from the nearest sample of a coarse parameter grid, then
// Newton steps on the stationarity conditions f = (s - p).s_u = 0,
// g = (s - p).s_v = 0 with the exact Jacobian, each step clamped to the
// domain and halved while it does not reduce the distance.
#include "splines/point_inversion.h"

#include <algorithm>
#include <cmath>

#include "splines/spline_surface_geometry.h"

namespace bf {

Result<SurfacePointInversion> invertPoint(const BSplineSurface& surface, const Eigen::Vector3d& target,
                                          const PointInversionOptions& o) {
  if (surface.dim != 1 && surface.dim != 3)
    return Result<SurfacePointInversion>::fail("point inversion needs d = 1 or d = 3, got d = " +
                                               std::to_string(surface.dim));
  if (!target.allFinite()) return Result<SurfacePointInversion>::fail("target point is not finite");
  const double u0 = surface.uBegin(), u1 = surface.uEnd(), v0 = surface.vBegin(), v1 = surface.vEnd();
  const int su = std::max(2, o.samplesU), sv = std::max(2, o.samplesV);
  double bestU = u0, bestV = v0, best = INFINITY;
  if (o.hasStart) {
    bestU = std::clamp(o.startU, u0, u1);
    bestV = std::clamp(o.startV, v0, v1);
  }
  for (int i = 0; i < (o.hasStart ? 0 : su); ++i)
    for (int j = 0; j < sv; ++j) {
      const double u = u0 + (u1 - u0) * i / (su - 1), v = v0 + (v1 - v0) * j / (sv - 1);
      const double d = (surfaceJet(surface, u, v).s - target).squaredNorm();
      if (d < best) {
        best = d;
        bestU = u;
        bestV = v;
      }
    }
  double u = bestU, v = bestV;
  const double tolU = o.parameterTolerance * (u1 - u0), tolV = o.parameterTolerance * (v1 - v0);
  SurfaceJet jet = surfaceJet(surface, u, v);
  double dist2 = (jet.s - target).squaredNorm();
  int iter = 0;
  for (; iter < o.maxIterations; ++iter) {
    const Eigen::Vector3d r = jet.s - target;
    const Eigen::Vector2d grad(r.dot(jet.su), r.dot(jet.sv));
    Eigen::Matrix2d J;
    J << jet.su.dot(jet.su) + r.dot(jet.suu), jet.su.dot(jet.sv) + r.dot(jet.suv),
        jet.su.dot(jet.sv) + r.dot(jet.suv), jet.sv.dot(jet.sv) + r.dot(jet.svv);
    Eigen::Vector2d step;
    // Newton where the Jacobian is positive definite (near a minimum);
    // otherwise a Gauss-Newton step with the first fundamental form.
    Eigen::LLT<Eigen::Matrix2d> llt(J);
    if (llt.info() == Eigen::Success) {
      step = -llt.solve(grad);
    } else {
      Eigen::Matrix2d V;
      V << jet.su.dot(jet.su), jet.su.dot(jet.sv), jet.su.dot(jet.sv), jet.sv.dot(jet.sv);
      step = -V.ldlt().solve(grad);
    }
    if (!step.allFinite()) break;
    // Clamp, then halve until the distance does not grow (beyond rounding:
    // near the solution the distance is flat to second order while Newton
    // still gains digits in the parameters).
    double lambda = 1.0;
    double nu = u, nv = v;
    SurfaceJet next;
    double nextDist2 = INFINITY;
    for (int h = 0; h < 30; ++h) {
      nu = std::clamp(u + lambda * step[0], u0, u1);
      nv = std::clamp(v + lambda * step[1], v0, v1);
      next = surfaceJet(surface, nu, nv);
      nextDist2 = (next.s - target).squaredNorm();
      if (nextDist2 <= dist2 * (1 + 1e-10) + 1e-300) break;
      lambda *= 0.5;
    }
    const bool small = std::abs(nu - u) <= tolU && std::abs(nv - v) <= tolV;
    if (nextDist2 > dist2 * (1 + 1e-10) + 1e-300) break;
    u = nu;
    v = nv;
    jet = next;
    dist2 = nextDist2;
    if (small) break;
  }
  SurfacePointInversion out;
  out.u = u;
  out.v = v;
  out.point = jet.s;
  out.distance = std::sqrt(dist2);
  out.iterations = iter;
  return out;
}

}  // namespace bf
