// Principal curvatures and shape metrics of a B-spline surface from its
// analytic derivatives (thesis Chapter III-B: A = -W V^-1, eigenvalues =
// principal curvatures; Chapter III-C: shape index, curvedness; do Carmo,
// "Differential Geometry of Curves and Surfaces", 1976, sec. 3-3).
#include "splines/spline_surface_geometry.h"

#include <cmath>

namespace bf {

SurfaceJet surfaceJet(const BSplineSurface& surface, double u, double v) {
  const SurfaceDerivatives d = evaluateSurfaceDerivatives(surface, u, v);
  SurfaceJet j;
  if (surface.dim == 1) {
    // Height field z(u, v) seen as the graph (u, v, z).
    j.s = {u, v, d.s[0]};
    j.su = {1.0, 0.0, d.su[0]};
    j.sv = {0.0, 1.0, d.sv[0]};
    j.suu = {0.0, 0.0, d.suu[0]};
    j.suv = {0.0, 0.0, d.suv[0]};
    j.svv = {0.0, 0.0, d.svv[0]};
  } else {
    j.s = d.s.head<3>();
    j.su = d.su.head<3>();
    j.sv = d.sv.head<3>();
    j.suu = d.suu.head<3>();
    j.suv = d.suv.head<3>();
    j.svv = d.svv.head<3>();
  }
  return j;
}

double shapeIndex(double k1, double k2) {
  if (k1 == k2) return k1 > 0 ? 1.0 : (k1 < 0 ? -1.0 : 0.0);
  return 2.0 / M_PI * std::atan((k1 + k2) / (k1 - k2));
}

double curvedness(double k1, double k2) { return std::sqrt(0.5 * (k1 * k1 + k2 * k2)); }

Result<SurfaceGeometry> surfaceGeometry(const BSplineSurface& surface, double u, double v, bool flipNormal) {
  if (surface.dim != 1 && surface.dim != 3)
    return Result<SurfaceGeometry>::fail("surface geometry needs d = 1 or d = 3, got d = " + std::to_string(surface.dim));
  const SurfaceJet j = surfaceJet(surface, u, v);
  Eigen::Vector3d n = j.su.cross(j.sv);
  const double len = n.norm();
  if (!(len > 1e-14 * j.su.norm() * j.sv.norm()) || !std::isfinite(len))
    return Result<SurfaceGeometry>::fail("surface is singular at (u, v) = (" + std::to_string(u) + ", " +
                                         std::to_string(v) + "): s_u x s_v = 0");
  n /= len;
  if (flipNormal) n = -n;
  SurfaceGeometry g;
  g.point = j.s;
  g.normal = n;
  g.firstForm << j.su.dot(j.su), j.su.dot(j.sv), j.su.dot(j.sv), j.sv.dot(j.sv);
  g.secondForm << n.dot(j.suu), n.dot(j.suv), n.dot(j.suv), n.dot(j.svv);
  // A = -W V^-1 (thesis III-B).  Its transpose -V^-1 W acts on parameter
  // directions (du, dv); both share the eigenvalues.  Solving the symmetric
  // generalised problem (-W) x = k V x keeps the eigenvalues real and sorted.
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> eig(-g.secondForm, g.firstForm);
  if (eig.info() != Eigen::Success)
    return Result<SurfaceGeometry>::fail("curvature eigenproblem failed at (" + std::to_string(u) + ", " +
                                         std::to_string(v) + ")");
  const Eigen::Vector2d k = eig.eigenvalues();  // ascending
  g.k1 = k[1];
  g.k2 = k[0];
  const Eigen::Vector2d e1 = eig.eigenvectors().col(1), e2 = eig.eigenvectors().col(0);
  g.direction1 = (e1[0] * j.su + e1[1] * j.sv).normalized();
  g.direction2 = (e2[0] * j.su + e2[1] * j.sv).normalized();
  g.gaussian = g.k1 * g.k2;
  g.mean = 0.5 * (g.k1 + g.k2);
  g.shapeIndex = shapeIndex(g.k1, g.k2);
  g.curvedness = curvedness(g.k1, g.k2);
  return g;
}

}  // namespace bf
