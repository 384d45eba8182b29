// Analytic differential geometry of B-spline surfaces: normal, first and
// second fundamental forms, principal curvatures and directions from
// A = -W V^-1 (thesis Chapter III-B), and the shape metrics of Chapter III-C
// (Gaussian and mean curvature, shape index, curvedness).
//
// Sign convention: curvatures are measured against the unit normal
// n = (s_u x s_v) / |s_u x s_v| (or its opposite with flipNormal).  With n
// pointing outward, a protrusion (a sphere seen from outside) has k1, k2 > 0,
// mean curvature > 0 and shape index +1; a pit has shape index -1.
#pragma once

#include <Eigen/Dense>

#include "core/result.h"
#include "splines/bspline_surface.h"

namespace bf {

// A surface point and its partial derivatives in R^3.  Height fields (d = 1)
// are embedded as (u, v, z(u, v)).
struct SurfaceJet {
  Eigen::Vector3d s, su, sv, suu, suv, svv;
};
SurfaceJet surfaceJet(const BSplineSurface& surface, double u, double v);

struct SurfaceGeometry {
  Eigen::Vector3d point, normal;        // unit normal
  Eigen::Matrix2d firstForm;            // V = [su.su su.sv; su.sv sv.sv]
  Eigen::Matrix2d secondForm;           // W = [n.suu n.suv; n.suv n.svv]
  double k1 = 0, k2 = 0;                // principal curvatures, k1 >= k2
  Eigen::Vector3d direction1, direction2;  // unit principal directions in R^3 (for k1, k2)
  double gaussian = 0, mean = 0;        // k1 k2 and (k1 + k2) / 2
  double shapeIndex = 0;                // (2/pi) atan((k1 + k2) / (k1 - k2)), in [-1, 1]
  double curvedness = 0;                // sqrt((k1^2 + k2^2) / 2)
};

// Fails where the surface is singular (s_u x s_v = 0) or d is not 1 or 3.
Result<SurfaceGeometry> surfaceGeometry(const BSplineSurface& surface, double u, double v, bool flipNormal = false);

// Shape index and curvedness from principal curvatures k1 >= k2 (thesis III-C);
// umbilics give +-1 by the sign of the curvature, planar points 0.
double shapeIndex(double k1, double k2);
double curvedness(double k1, double k2);

}  // namespace bf
