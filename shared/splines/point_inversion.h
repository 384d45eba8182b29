// Point inversion on a B-spline surface: the parameters (u*, v*) of the
// surface point closest to a given point in R^3 (height fields: the graph
// (u, v, z)).  Coarse sampling for the start, then Newton's method on
// (s - p).s_u = (s - p).s_v = 0, clamped to the parameter domain.
// Piegl & Tiller, "The NURBS Book", 2nd ed. 1997, sec. 6.1.
#pragma once

#include <Eigen/Dense>

#include "core/result.h"
#include "splines/bspline_surface.h"

namespace bf {

struct PointInversionOptions {
  int samplesU = 16, samplesV = 16;  // coarse grid for the starting point
  int maxIterations = 50;
  double parameterTolerance = 1e-14; // relative to the domain size
  // A known nearby parameter (the vertex's parameter of a parameterization) replaces the coarse
  // grid search when given (hasStart), which then costs one evaluation instead of samplesU x samplesV.
  bool hasStart = false;
  double startU = 0, startV = 0;
};

struct SurfacePointInversion {
  double u = 0, v = 0;
  Eigen::Vector3d point;  // s(u, v)
  double distance = 0;
  int iterations = 0;
};

Result<SurfacePointInversion> invertPoint(const BSplineSurface& surface, const Eigen::Vector3d& target,
                                          const PointInversionOptions& options = {});

}  // namespace bf
