// Cubic Hermite blending surfaces (thesis Chapter IV-E; Filkins, Tuohy &
// Patrikalakis, "Computational methods for blending approximations",
// Engineering with Computers 9 (1993)) and the seam tangent-plane check.
#include "splines/hermite_blend.h"

#include <algorithm>
#include <cmath>

#include "splines/spline_surface_geometry.h"

namespace bf {
namespace {

// Rail point C(t), its t-derivative, cross tangent T(t) and T'(t).
struct RailJet {
  Eigen::Vector3d c, ct, tan, tant;
};

RailJet railJet(const BlendRail& r, double t) {
  const Eigen::Vector2d d = r.end - r.start;
  const Eigen::Vector2d p = r.start + t * d;
  const SurfaceJet j = surfaceJet(*r.surface, p[0], p[1]);
  RailJet out;
  out.c = j.s;
  out.ct = d[0] * j.su + d[1] * j.sv;
  out.tan = r.scale * (r.cross[0] * j.su + r.cross[1] * j.sv);
  // d/dt of the cross derivative: second derivatives along d.
  out.tant = r.scale * (r.cross[0] * (d[0] * j.suu + d[1] * j.suv) + r.cross[1] * (d[0] * j.suv + d[1] * j.svv));
  return out;
}

}  // namespace

BlendPoint evaluateHermiteBlend(const BlendRail& rail1, const BlendRail& rail2, double s, double t) {
  const RailJet a = railJet(rail1, t), b = railJet(rail2, t);
  const double h1 = s * s * (2 * s - 3) + 1, h2 = 1 - h1, h3 = s * (s - 1) * (s - 1), h4 = s * s * (s - 1);
  const double d1 = 6 * s * s - 6 * s, d2 = -d1, d3 = 3 * s * s - 4 * s + 1, d4 = 3 * s * s - 2 * s;
  BlendPoint p;
  p.b = h1 * a.c + h2 * b.c + h3 * a.tan + h4 * b.tan;
  p.bs = d1 * a.c + d2 * b.c + d3 * a.tan + d4 * b.tan;
  p.bt = h1 * a.ct + h2 * b.ct + h3 * a.tant + h4 * b.tant;
  return p;
}

double blendSeamAngleDegrees(const BlendRail& rail1, const BlendRail& rail2, bool atRail2, int samples) {
  const BlendRail& r = atRail2 ? rail2 : rail1;
  double worst = 0.0;
  samples = std::max(2, samples);
  for (int i = 0; i < samples; ++i) {
    const double t = static_cast<double>(i) / (samples - 1);
    const BlendPoint p = evaluateHermiteBlend(rail1, rail2, atRail2 ? 1.0 : 0.0, t);
    const Eigen::Vector2d q = r.start + t * (r.end - r.start);
    const SurfaceJet j = surfaceJet(*r.surface, q[0], q[1]);
    const Eigen::Vector3d nb = p.bs.cross(p.bt).normalized(), ns = j.su.cross(j.sv).normalized();
    // Planes, not oriented normals: the angle is between 0 and 90 degrees.
    const double c = std::min(1.0, std::abs(nb.dot(ns)));
    worst = std::max(worst, std::acos(c) * 180.0 / M_PI);
  }
  return worst;
}

}  // namespace bf
