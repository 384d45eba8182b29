// Angle- or area-weighted vertex normals (see vertex_normals.h).
// Thuermer & Wuethrich 1998, "Computing vertex normals from polygonal facets".
#include "features/vertex_normals.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace bf {
namespace {

constexpr int kNext[3] = {1, 2, 0};

// atan(t) = t + t^3 g(t^2) on [0, 1], g of degree 20: the Chebyshev
// interpolant of (atan(sqrt z) - sqrt z) / z^1.5 on z in [0, 1], computed in
// 60-digit arithmetic and rounded to double (|error| < 4e-17, below the
// rounding of the coefficients).  Measured against libm: within 2 ulp.
constexpr double kAtanPoly[21] = {-0.3333333333333333,    0.19999999999999554,   -0.14285714285648404,
                                  0.11111111107234799,    -0.09090908969557403,  0.07692305354678655,
                                  -0.06666636435777692,   0.05882074956371294,   -0.05261265735709454,
                                  0.04752086773576656,    -0.04308119655330471,  0.03872640214042632,
                                  -0.033750132001619734,  0.027567942297344678,  -0.020238706986393514,
                                  0.012756172907694298,   -0.006575683344151699, 0.002622977891906089,
                                  -0.0007518472526973822, 0.0001368724853148122, -1.1832505417555692e-05};

// atan2(y, x) for y > 0 and x > -y, in (0, 3 pi / 4): here the angle of a
// corner that is not the largest of its triangle (acute, up to rounding).
// libm's atan2 was most of the cost of the normals; this is one division and
// a polynomial (Estrin's scheme: short dependency chains), with selects
// rather than branches (which way they go is a coin toss on a mesh), and is
// portable (the WASM build gets the same numbers).
inline double acuteAngle(double y, double x) {
  const double lo = std::min(x, y), hi = std::max(x, y);
  const double t = lo / hi, z = t * t;  // t in (-1, 1]
  const double z2 = z * z, z4 = z2 * z2, z8 = z4 * z4, z16 = z8 * z8;
  const double* c = kAtanPoly;
  double p[10];
  for (int i = 0; i < 10; ++i) p[i] = c[2 * i] + c[2 * i + 1] * z;
  const double q0 = p[0] + p[1] * z2, q1 = p[2] + p[3] * z2, q2 = p[4] + p[5] * z2, q3 = p[6] + p[7] * z2,
               q4 = p[8] + p[9] * z2;
  const double r0 = q0 + q1 * z4, r1 = q2 + q3 * z4, r2 = q4 + c[20] * z4;
  const double g = (r0 + r1 * z8) + r2 * z16;
  const double a = t + t * z * g;  // atan(t)
  // y > x: atan2(y, x) = pi/2 - atan(x / y), pi/2 = M_PI_2 + 6.12e-17.
  const bool steep = y > x;
  const double base = steep ? M_PI_2 : 0.0, sign = steep ? -1.0 : 1.0,
               low = steep ? 6.123233995736766e-17 : 0.0;
  return (base + sign * a) + low;
}

}  // namespace

VertexNormals vertexNormals(const TriangleMesh& mesh, NormalWeighting weighting) {
  const size_t nv = mesh.vertices.size();
  VertexNormals out;
  out.normals.assign(3 * nv, 0.0);  // the weighted sums first, normalised in place below
  out.fallback.assign(nv, 0);
  double* sum = out.normals.data();
  auto add = [sum](int v, const Eigen::Vector3d& x) {
    sum[3 * v] += x.x();
    sum[3 * v + 1] += x.y();
    sum[3 * v + 2] += x.z();
  };
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d* p[3] = {&mesh.vertices[t[0]], &mesh.vertices[t[1]], &mesh.vertices[t[2]]};
    // Edge k is opposite corner k.
    const Eigen::Vector3d e[3] = {*p[2] - *p[1], *p[0] - *p[2], *p[1] - *p[0]};
    const Eigen::Vector3d cross = e[2].cross(-e[1]);
    const double twiceArea = cross.norm();
    if (!(twiceArea > 0.0)) continue;  // degenerate: no direction to contribute
    if (weighting == NormalWeighting::kArea) {
      for (int k = 0; k < 3; ++k) add(t[k], cross);
      continue;
    }
    const Eigen::Vector3d unit = cross * (1.0 / twiceArea);
    // The corner angle is atan2(|e1 x e2|, e1.e2) (accurate near 0 and pi,
    // unlike acos), and |e1 x e2| is twice the area at every corner.  The
    // corner opposite the longest edge has the largest angle (>= pi/3): it is
    // pi minus the other two (no cancellation), which are acute.
    const double l0 = e[0].squaredNorm(), l1 = e[1].squaredNorm(), l2 = e[2].squaredNorm();
    const int big = l0 >= l1 && l0 >= l2 ? 0 : l1 >= l2 ? 1 : 2;
    const int i = kNext[big], j = kNext[i];
    // From corner k, p[k + 1] - p[k] = e[k + 2] and p[k + 2] - p[k] = -e[k + 1] (indices mod 3).
    const double dot[3] = {-e[2].dot(e[1]), -e[0].dot(e[2]), -e[1].dot(e[0])};
    const double angleI = acuteAngle(twiceArea, dot[i]);
    const double angleJ = acuteAngle(twiceArea, dot[j]);
    const double angleBig = std::max(0.0, M_PI - angleI - angleJ);
    add(t[i], angleI * unit);
    add(t[j], angleJ * unit);
    add(t[big], angleBig * unit);
  }
  for (size_t v = 0; v < nv; ++v) {
    const Eigen::Vector3d s(sum[3 * v], sum[3 * v + 1], sum[3 * v + 2]);
    const double len = s.norm();
    const bool ok = len > 0.0 && std::isfinite(len);
    const Eigen::Vector3d n = ok ? Eigen::Vector3d(s / len) : Eigen::Vector3d(0, 0, 1);
    if (!ok) out.fallback[v] = 1;
    for (int k = 0; k < 3; ++k) sum[3 * v + k] = n[k];
  }
  return out;
}

}  // namespace bf
