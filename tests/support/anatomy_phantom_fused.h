// The fused-sulcus variant of the folded anatomy phantom
// (options.fusedFundus = j >= 0): the thickness raised around one fundus
// until the offset folds, the pial trimmed at the sulcal midline, and the
// closed forms the tests compare a fused-pial algorithm against
// (midlineHeight, fusedHeight, pialHeight).
//
// In a real brain many sulci are fused: the grey matter of the two banks
// touches, the pial surface does not enter the sulcus, and the pial is then
// not the normal offset of the white.  Here the thickness is raised smoothly
// around fundus j,
//     t(theta) = t + (T - t) S(|theta - theta_j| / w),
//     S(x) = 1 - (10 x^3 - 15 x^4 + 6 x^5) on [0, 1], 0 beyond
// (C2; T = fusedThickness, w = fusedHalfWidthDeg), with T above the fundus's
// concave meridian radius r^2 / (r'' - r) = (R - A)^2 / (4 N^2 A - (R - A))
// (5.205 mm at the defaults; the parallel curvature is convex there), so
// the offset white + t(theta) n folds over itself across the cone
// theta = theta_j (a swallowtail: the two banks' offsets cross on it, then
// run on past it to two cusps).  The profile r and t are mirror-symmetric
// about the cone, which is therefore the sulcal midline.  The fused pial is
// each bank's offset trimmed at the cone: the upper bank's white + t(theta) n
// for theta in [0, theta_c], where theta_c < theta_j is where that offset
// first meets the cone, and the mirror image below; the two meet in a crease
// circle on the cone (fusedCrease).  At the defaults (T 6, w 12 deg, j = 2)
// theta_j - theta_c = 2.46 deg, t(theta_c) = 5.78 mm, the crease lies
// 42.80 mm from the centre (5.80 mm beyond the white fundus along the cone;
// the untrimmed offset's fundus point would be at 43) and each bank meets the
// cone at about 46 deg (a 92 deg V).  The white normals of
// (theta_c, 2 theta_j - theta_c) cross the cone before their own offset: no
// pial point is their column end; their normal ray meets the other bank.
// makeAnatomyPhantom checks that the kept profile is star-shaped about the
// centre (its polar angle strictly increasing: a simple curve, so the
// surface of revolution is embedded) and outside the white.
//
// Truth for an algorithm that builds the pial by pushing each white vertex
// out along its normal, limited by the sulcal midline (all in the meridian
// plane: a white point's normal stays in it):
//   midlineHeight(theta): distance along the white normal to the cone, for
//     the two banks of fundus j (between its neighbouring crests), +inf
//     elsewhere; at the fundus itself (normal in the cone) its limit, the
//     concave radius: the normals near the fundus meet the cone at the focal
//     circle, 5.205 mm out, below the crease (5.80).
//   fusedHeight(theta) = min(t(theta), midlineHeight(theta) - g / 2), g =
//     fusedGap.  It is t(theta) up to near theta_c and midlineHeight - g / 2
//     across it: from 5.68 mm at theta_c down to 5.105 at the fundus, so
//     white + fusedHeight n runs down beside the cone from the crease to the
//     focal circle and back up the other side: a slit ~0.6 mm deep below
//     the crease, each side within g/2 of the cone, not the crease itself.
//     On the white's connectivity that surface is embedded (meshSelfIntersects;
//     test_anatomy_phantom_fused.cpp).
//   pialHeight(theta): distance along the white normal to the fused pial:
//     t(theta) on the kept parts, the other bank's hit across the trimmed one
//     (white + pialHeight n swaps the banks there and self-intersects).
// Measured (test_anatomy_phantom_fused.cpp): the Laplace columns do NOT fold
// on this fused sulcus (0 folded triangles, 0 crossings, as without fusion):
// streamlines cannot cross, and this shallow, wide sulcus is resolved by the
// 0.5 mm grid; its columns leave the normals and end in order beside the
// crease on their own bank.
// Other truth in the fused variant: the white's queries are unchanged; the
// pial circles (fundi, crests, atlasBorders [1]) are the white circles'
// normal rays' hits (the fused fundus's is the crease); columnEnd uses
// pialHeight; gyrusAt / slopeAt decide points whose foot is on the fused
// banks by their side of the cone (footOf's default shell grows to
// max(t, T) + atlasOutside; beyond the focal distance the foot of smallest
// |h| may be on the other bank, so for such points footOf's theta is not
// their bank); geodesicDistanceToFundus is valid on the white only;
// foldDepth is at a fundus other than j (the pial's over the fused profile);
// the atlas is the non-fused one (a shell up to t + atlasOutside along the
// normals): it does not label the thicker grey around fundus j.
// The fused pial's mesh is in anatomy_phantom_mesh.h.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "anatomy_phantom_profile.h"
#include "core/result.h"

namespace bf::test {

inline bool AnatomyPhantom::fused() const { return options.fusedFundus >= 0; }
inline double AnatomyPhantom::fusedTheta() const {
  return fundusTheta(options.fusedFundus);
}  // theta_j of the fused fundus
// t(theta): the thickness of the untrimmed offset (options.thickness everywhere when not fused).
inline double AnatomyPhantom::thicknessAt(double th) const {
  if (!fused()) return t();
  const double x = std::abs(th - fusedTheta()) / (options.fusedHalfWidthDeg * M_PI / 180);
  if (x >= 1) return t();
  return t() + (options.fusedThickness - t()) * (1 - x * x * x * (10 - 15 * x + 6 * x * x));
}
inline double AnatomyPhantom::maxThickness() const {
  return fused() ? std::max(t(), options.fusedThickness) : t();
}
// The untrimmed offset white + t(theta) n in (rho, z), and its polar angle.
inline Eigen::Vector2d AnatomyPhantom::thickOffset(double th) const {
  return offsetProfile(th, thicknessAt(th));
}
inline double AnatomyPhantom::thickOffsetPolar(double th) const {
  const Eigen::Vector2d q = thickOffset(th);
  return std::atan2(q.x(), q.y());
}
// White points of the two banks of the fused fundus: between its neighbouring crests.
inline bool AnatomyPhantom::inFusedBanks(double th) const {
  return fused() && std::abs(th - fusedTheta()) < M_PI / (2 * N());
}
// Distance along the white's outward normal at theta to the midline cone (polar angle theta_j); +inf off
// the banks or where the normal ray misses the cone's half-line; at the fundus itself (whose normal lies
// in the cone) the limit, fusedFundusRadius (the neighbouring normals meet the cone at the focal circle).
inline double AnatomyPhantom::midlineHeight(double th) const {
  if (!inFusedBanks(th)) return HUGE_VAL;
  const double tj = fusedTheta();
  if (std::abs(th - tj) < 1e-9) return fusedFundusRadius;
  const Eigen::Vector2d u(std::sin(tj), std::cos(tj)), p = profile(th), n = normal2(th);
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
  };
  const double cn = cross(n, u);
  if (cn == 0) return HUGE_VAL;
  const double h = -cross(p, u) / cn;
  if (!(h > 0) || (p + h * n).dot(u) <= 0) return HUGE_VAL;
  return h;
}
// The new algorithm's expected thickness at white parameter theta: min(t(theta), midlineHeight(theta) -
// g / 2), g = options.fusedGap; t when not fused.
inline double AnatomyPhantom::fusedHeight(double th) const {
  return fused() ? std::min(thicknessAt(th), midlineHeight(th) - 0.5 * options.fusedGap) : t();
}
// Distance along the white's outward normal at theta to the (fused) pial surface: t(theta) on the trimmed
// banks' kept parts (theta <= theta_c or >= 2 theta_j - theta_c), and across [theta_c, 2 theta_j - theta_c]
// (normals that cross the cone before reaching their own offset) the hit on the other bank's kept part,
// solved on the analytic profile.  t when not fused.
inline double AnatomyPhantom::pialHeight(double th) const {
  if (!fused()) return t();
  const double tj = fusedTheta(), tc = fusedCreaseTheta;
  if (std::abs(th - tj) < 1e-9)
    return std::hypot(fusedCrease.rho, fusedCrease.z - options.centre.z()) - r(tj);
  if (th > tj) th = 2 * tj - th;  // the profile and t are mirror-symmetric about the cone
  if (th <= tc) return thicknessAt(th);
  const Eigen::Vector2d p = profile(th), n = normal2(th);
  auto side = [&](double a) {
    const Eigen::Vector2d d = thickOffset(a) - p;
    return d.x() * n.y() - d.y() * n.x();
  };
  const double a0 = 2 * tj - tc, a1 = tj + M_PI / (2 * N()), step = 1e-4;
  double x0 = a0, s0 = side(a0);
  if (s0 == 0) return (thickOffset(a0) - p).dot(n);
  for (double x1 = a0 + step; x0 < a1; x1 += step) {
    const double s1 = side(x1);
    if ((s1 < 0) != (s0 < 0)) {
      double lo = x0, hi = x1;
      for (int it = 0; it < 80 && hi - lo > 1e-15; ++it) {
        const double mid = 0.5 * (lo + hi);
        if ((side(mid) < 0) == (s0 < 0))
          lo = mid;
        else
          hi = mid;
      }
      return (thickOffset(0.5 * (lo + hi)) - p).dot(n);
    }
    x0 = x1;
    s0 = s1;
  }
  return std::nan("");
}

namespace phantom_detail {

// Solves the crease (fusedCreaseTheta, fusedCrease, fusedFundusRadius) and
// fails when the options do not make a simple fused pial; nothing to do when
// not fused.
inline Status solveFusedCrease(AnatomyPhantom& ph) {
  const PhantomOptions& options = ph.options;
  const int N = options.fundi;
  // The fused sulcus: the upper bank's offset white + t(theta) n first meets the cone at theta_c (it
  // crosses it there, the swallowtail's double point, when t(theta_j) exceeds the focal distance r^2 /
  // (r'' - r) at the fundus); the kept profile must then be star-shaped about the centre (polar angle
  // strictly increasing: simple, and the surface of revolution embedded) and outside the white.
  auto failWith = [](const std::string& msg) { return Status::fail(msg); };
  if (ph.fused()) {
    const double rf = options.radius - options.amplitude, curv = 4.0 * N * N * options.amplitude;
    if (!(curv > rf)) return failWith("phantom: fused: the fundus is not concave (4 N^2 A <= R - A)");
    ph.fusedFundusRadius = rf * rf / (curv - rf);
    if (!(options.fusedThickness > ph.fusedFundusRadius))
      return failWith("phantom: fused: fusedThickness " + std::to_string(options.fusedThickness) +
                      " mm does not exceed the fundus's concave radius " +
                      std::to_string(ph.fusedFundusRadius) +
                      " mm: the offset does not fold, there is nothing to fuse");
    const double tj = ph.fusedTheta(), a0 = tj - M_PI / (2 * N);
    const int steps = 20000;
    double lo = -1, hi = -1;
    for (int k = 1; k <= steps && lo < 0; ++k) {
      const double x0 = a0 + (tj - a0) * (k - 1) / steps, x1 = a0 + (tj - a0) * k / steps;
      if (ph.thickOffsetPolar(x0) < tj && ph.thickOffsetPolar(x1) >= tj) lo = x0, hi = x1;
    }
    if (lo < 0 || tj - hi < 1e-6)
      return failWith("phantom: fused: the offset does not cross the midline cone");
    for (int it = 0; it < 100 && hi - lo > 1e-15; ++it) {
      const double mid = 0.5 * (lo + hi);
      (ph.thickOffsetPolar(mid) < tj ? lo : hi) = mid;
    }
    ph.fusedCreaseTheta = 0.5 * (lo + hi);
    const Eigen::Vector2d x = ph.thickOffset(ph.fusedCreaseTheta);
    ph.fusedCrease = PhantomCircle{tj, x.x(), options.centre.z() + x.y()};
    double prev = -1;
    for (int k = 0; k <= 40000; ++k) {  // the upper half of the kept profile; the lower one is its mirror
      const double th = ph.fusedCreaseTheta * k / 40000, psi = ph.thickOffsetPolar(th);
      if (k > 0 && !(psi > prev)) return failWith("phantom: fused: the trimmed pial profile is not simple");
      if (!(ph.thickOffset(th).norm() > ph.r(psi) + 0.1 * options.thickness))
        return failWith("phantom: fused: the trimmed pial profile comes near the white");
      prev = psi;
    }
  }
  return Status::ok();
}

}  // namespace phantom_detail

}  // namespace bf::test
