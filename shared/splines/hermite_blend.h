// Cubic Hermite blending surface between two B-spline patches along rail
// curves (thesis Chapter IV-E, after Filkins et al. [24]):
//   B(s, t) = H1(s) C1(t) + H2(s) C2(t) + H3(s) T1(t) + H4(s) T2(t),
//   H1 = s^2 (2s - 3) + 1, H2 = 1 - H1, H3 = s (s - 1)^2, H4 = s^2 (s - 1),
// with C_i(t) = S_i(c_i(t)) and T_i the cross-boundary tangents of S_i, so
// that B meets each patch with a common tangent plane (GC^1).
#pragma once

#include <Eigen/Dense>

#include "splines/bspline_surface.h"

namespace bf {

// A rail: the straight parameter-space segment c(t) = start + t (end - start),
// t in [0, 1], on `surface` (d = 1 or 3), and the cross tangent
// T(t) = scale * (cross . grad) S(c(t)), a derivative of S across the rail.
// For a seam leaving patch 1 through u = u_max use cross = (1, 0); for
// entering patch 2 at u = u_min also (1, 0) (the blend runs from 1 to 2).
struct BlendRail {
  const BSplineSurface* surface = nullptr;
  Eigen::Vector2d start = Eigen::Vector2d::Zero(), end = Eigen::Vector2d::Zero();
  Eigen::Vector2d cross = Eigen::Vector2d(1.0, 0.0);
  double scale = 1.0;
};

struct BlendPoint {
  Eigen::Vector3d b, bs, bt;  // B and its partial derivatives in s and t
};

BlendPoint evaluateHermiteBlend(const BlendRail& rail1, const BlendRail& rail2, double s, double t);

// Largest angle (degrees) between the blend's tangent plane and the patch's
// tangent plane along one seam (s = 0: rail1's patch, s = 1: rail2's), over
// `samples` values of t in [0, 1].
double blendSeamAngleDegrees(const BlendRail& rail1, const BlendRail& rail2, bool atRail2, int samples = 101);

}  // namespace bf
