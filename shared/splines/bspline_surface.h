// Tensor-product B-spline surfaces s(u, v) = sum_ij c_ij N_i(u) M_j(v) with
// coefficients in R^d (d = 1 height field, d = 3 parametric surface), in
// FITPACK's layout (Dierckx 1993 ch. 2; regrid/parsur).  Thesis Chapter IV-B.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace bf {

struct BSplineSurface {
  int degreeU = 3, degreeV = 3;
  int dim = 1;
  std::vector<double> knotsU, knotsV;  // FITPACK layout, nu and nv knots
  // (nu-ku-1) x (nv-kv-1) coefficients of dim numbers, u-major:
  // coefficient (i, j) is [((i * (nv-kv-1)) + j) * dim, ... + dim).
  std::vector<double> coefficients;
  double residual = 0.0;    // F: sum of squared residuals on the data grid
  double smoothingP = 0.0;  // Dierckx's p; +inf for a least-squares spline
  // Periodic in u / v (parsur's ipar): the knots are continued by the period
  // and the last degree coefficients of that direction repeat the first ones;
  // evaluation wraps the parameter into the domain instead of clamping it.
  bool periodicU = false, periodicV = false;

  int coefficientsU() const { return static_cast<int>(knotsU.size()) - degreeU - 1; }
  int coefficientsV() const { return static_cast<int>(knotsV.size()) - degreeV - 1; }
  double uBegin() const { return knotsU[degreeU]; }
  double uEnd() const { return knotsU[knotsU.size() - degreeU - 1]; }
  double vBegin() const { return knotsV[degreeV]; }
  double vEnd() const { return knotsV[knotsV.size() - degreeV - 1]; }
};

// Value or partial derivative d^(du+dv) s / du^du dv^dv at (u, v), clamped to
// the domain.  Orders above the degree give zero.
Eigen::VectorXd evaluateSurface(const BSplineSurface& surface, double u, double v, int du = 0, int dv = 0);

// Boehm knot insertion in one direction (0 = u, 1 = v): the knot x (inside
// the domain) is added once, the surface is unchanged.  The result is stored
// as an open spline in that direction (periodicU/V cleared), which
// represents the same surface on the domain.
void insertSurfaceKnot(BSplineSurface& surface, int direction, double x);

// All partial derivatives up to second order at once (value, s_u, s_v,
// s_uu, s_uv, s_vv), for the differential geometry.
struct SurfaceDerivatives {
  Eigen::VectorXd s, su, sv, suu, suv, svv;
};
SurfaceDerivatives evaluateSurfaceDerivatives(const BSplineSurface& surface, double u, double v);

}  // namespace bf
