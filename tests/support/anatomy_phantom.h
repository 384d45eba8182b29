// The folded anatomy phantom: a white/pial surface pair whose fundi and
// crests are analytic circles, an atlas whose region borders are displaced a
// known arc from the fundi, and an unlabelled medial wall, for the tests of
// the anatomy, macro-element and element stages (thesis V-B/C/D, VI-A/B: the
// sulcal boundaries follow the fundi, the atlas only names the gyri).
//
// Geometry (all relative to `centre`, z superior).  The white surface is the
// surface of revolution about the z axis whose radius at polar angle theta
// (from +z) is
//     r(theta) = R + A cos(2 N theta),
// so it needs no window: the poles are crests (cos = 1 at theta = 0 and pi,
// and r is even about both poles, hence smooth there), the N fundus circles
// lie at theta_j = (2 j + 1) pi / (2 N), j = 0..N-1 (r = R - A), and the
// crest circles at theta = j pi / N, j = 0..N (r = R + A; j = 0 and N are the
// poles, circles of radius 0).  Gyri: the N + 1 regions between consecutive
// fundi (two polar caps and N - 1 bands), gyrus g = 1..N+1 holding crest
// g - 1.  The pial surface is the exact offset of the white by t along the
// analytic unit normal; the column of a white point is its normal segment
// [P, P + t n].  In the meridian plane (rho, z) with e_r = (sin, cos),
// e_theta = (cos, -sin): P = r e_r, P' = r' e_r + r e_theta, and the outward
// normal is n = (r e_r - r' e_theta) / |P'|, at angle beta = theta -
// atan2(r', r) from +z.  The arc of the offset at height h is therefore
// s_h(theta) = s_0(theta) + h beta(theta) (ds_h = (1 + h kappa) ds_0, kappa ds_0 = d beta).
//
// Depth below the convex hull (measured on the meshes by the tests): 4.17 mm
// at every fundus at the defaults, the same on both surfaces (the hull of an
// offset is the offset of the hull); near a crest the surface touches its
// hull on a band (~4 mm wide on the white, ~5.5 on the pial) centred on the
// crest circle, so depth has a plateau of 0 there, not a point minimum.
//
// What the anatomy stage should find: gyri g and g + 1 are the neighbours
// sharing fundus g - 1 (sulcal boundary on the fundus: the fundus circle
// outside the wedge); gyrus g's line of symmetry is its crest circle outside
// the wedge (the caps' crests are the poles); its ribs run along meridians
// between its fundi; the atlas names the gyri but its borders are off.
//
// Medial wall: azimuths within `wedgeHalfAngleDeg` of 180 deg (facing -x, the
// medial side of a right hemisphere) are non-neocortex: the atlas leaves them
// at 0 and gyrusAt() returns 0 there, so every band is a strip from one wedge
// edge to the other and each cap a sector.
//
// Atlas: a LabelVolume on a `voxelSize` grid; a voxel is labelled when its
// centre lies in the shell from `atlasInside` inside the white to
// `atlasOutside` outside the pial (measured along the white's normal) and
// outside the wedge.  Its label is the gyrus of its column's white foot, with
// every border moved `atlasShift` mm of white meridian arc past its fundus
// toward -z (inferior).  Label indices are 2 g (AAL's right-hemisphere
// labels are even), names Phantom_G<g>_R, codes AAL-like: group * 1000 +
// 10 g + 2 (group 2 frontal for the top third of the gyri, 6 parietal for
// the middle, 8 temporal for the bottom).
//
// Mesh: a geodesic icosphere (class I, frequency chosen for `targetEdge`)
// mapped through the profile, with the polar angle reparametrised so that
// meridian arc of the mid-surface (h = t / 2) is uniform; white and pial share
// the connectivity.  Triangles counter-clockwise seen from outside.
//
// Fused variant (options.fusedFundus = j >= 0).  In a real brain many sulci
// are fused: the grey matter of the two banks touches, the pial surface does
// not enter the sulcus, and the pial is then not the normal offset of the
// white.  Here the thickness is raised smoothly around fundus j,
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
// Fused pial mesh: NOT the white's connectivity (pial vertex v is no longer
// white vertex v's column end, so vertexTheta does not describe it; use
// pialVertexTheta / pialVertexPhi).  Mapping white vertices to the trimmed
// profile would collapse the trimmed band onto the crease, and triangles of a
// geodesic sphere straddling the crease would cut its 92 deg corner by up to
// ~0.2 mm (a 0.65 mm chord across it sags 0.33 cos 46 deg); instead the pial
// is meshed in rings of latitude along its own arc, one ring exactly on the
// crease (fusedPialMesh): its vertices lie on the analytic profile, its edge
// midpoints and centroids within 0.021 mm of it (measured).  The white is
// the non-fused phantom's, vertex for vertex.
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
//
// Header-only, core types only (no CGAL, no native IO).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "core/result.h"
#include "surfaces/triangle_mesh.h"
#include "volume/label_table.h"
#include "volume/volume.h"

namespace bf::test {

struct PhantomOptions {
  double radius = 40;             // R, mm: mean radius of the white profile
  double amplitude = 3;           // A, mm: crests at R + A, fundi at R - A
  int fundi = 5;                  // N >= 1: fundus circles; N + 1 gyri (2 polar caps, N - 1 bands)
  double thickness = 2.5;         // t, mm: pial = white + t n
  double wedgeHalfAngleDeg = 30;  // medial wall: |azimuth - 180 deg| <= this
  double targetEdge = 0.65;       // mm, mean edge length of the meshes (approximately)
  double atlasShift = 2;          // mm of white meridian arc from each fundus to its atlas border, toward -z
  double atlasInside = 1, atlasOutside = 1;  // mm: the atlas shell around [white, pial]
  double voxelSize = 1;                      // mm, atlas grid
  Eigen::Vector3d centre{50, 0, 0};          // world mm; x > 0 puts the phantom in a right hemisphere
  // The fused sulcus (see "Fused variant" above): fundus `fusedFundus` (0..N-1; -1 none) gets thickness
  // t(theta) = t + (fusedThickness - t) S(|theta - theta_j| / w), S(x) = 1 - (10 x^3 - 15 x^4 + 6 x^5) on
  // [0, 1], 0 beyond (C2), w = fusedHalfWidthDeg; fusedThickness must exceed the fundus's concave radius
  // (5.2 mm at the defaults) and w stay below 180 / N deg (the raise ends before the neighbouring fundi).
  int fusedFundus = -1;
  double fusedThickness = 6;      // mm, t(theta_j)
  double fusedHalfWidthDeg = 12;  // w, deg of polar angle
  double fusedGap = 0.2;          // g, mm: the gap fusedHeight() keeps between the banks
};

enum class PhantomSurface { White, Pial };

// A circle about the vertical axis through the centre: radius rho, world
// height z, at white parameter theta (its white foot's polar angle).
struct PhantomCircle {
  double theta = 0, rho = 0, z = 0;
};

// Where a point lies relative to the white surface: the white foot's polar
// angle and azimuth, and the height along the foot's normal (0 on the white,
// t on the pial).  `found` is false outside the tubular neighbourhood searched.
struct PhantomFoot {
  bool found = false;
  double theta = 0, phi = 0, height = 0;
};

struct PhantomGyrus {
  int id = 0;          // 1..N+1, north to south
  int atlasIndex = 0;  // 2 id
  int atlasCode = 0;   // group * 1000 + 10 id + 2
  int group = 0;       // AAL lobe group: 2 frontal, 6 parietal, 8 temporal
  std::string name;    // Phantom_G<id>_R
};

struct AnatomyPhantom {
  PhantomOptions options;
  // Failure: the options cannot make a simple phantom; then the meshes and
  // the atlas are empty and the truth queries must not be called.
  Status status;
  TriangleMesh white, pial;
  LabelVolume atlas;
  // Per white vertex (and per pial vertex when not fused: then pial vertex v is white vertex v's column end):
  // the white foot's polar angle and azimuth.
  std::vector<double> vertexTheta, vertexPhi;
  // Per pial vertex: the white parameter of the bank it is the offset of, and its azimuth (equal to the
  // above when not fused; fused, the pial has its own mesh and the crease ring gets theta_c, the upper bank).
  std::vector<double> pialVertexTheta, pialVertexPhi;
  std::string tableText;  // "index name code" per line (aal.nii.txt layout)
  LabelTable table;
  std::vector<PhantomGyrus> gyri;  // by id - 1
  // Per surface (index 0 white, 1 pial): fundus circles j = 0..N-1 and crest
  // circles j = 0..N (the first and last of radius 0: the poles).
  std::array<std::vector<PhantomCircle>, 2> fundi, crests;
  // Per surface: the atlas border circles, one per fundus: the white point
  // `atlasShift` arc inferior to white fundus j, and that point's column end.
  std::array<std::vector<PhantomCircle>, 2> atlasBorders;
  double minConcaveRadius = 0;  // mm, smallest concave principal radius of the white (t must stay below it)
  // Per surface: mm, every fundus below the convex hull (the same for all of them).
  std::array<double, 2> foldDepth{0, 0};

  // --- the profile (meridian plane, relative to the centre) ---
  double R() const { return options.radius; }
  double A() const { return options.amplitude; }
  int N() const { return options.fundi; }
  double t() const { return options.thickness; }
  double r(double th) const { return R() + A() * std::cos(2 * N() * th); }
  double dr(double th) const { return -2.0 * N() * A() * std::sin(2 * N() * th); }
  // White point and unit normal in (rho, z).
  Eigen::Vector2d profile(double th) const { return r(th) * Eigen::Vector2d(std::sin(th), std::cos(th)); }
  Eigen::Vector2d normal2(double th) const {
    const double rr = r(th), d = dr(th);
    const Eigen::Vector2d er(std::sin(th), std::cos(th)), et(std::cos(th), -std::sin(th));
    return (rr * er - d * et) / std::hypot(rr, d);
  }
  Eigen::Vector2d offsetProfile(double th, double h) const { return profile(th) + h * normal2(th); }
  double normalAngle(double th) const { return th - std::atan2(dr(th), r(th)); }  // beta
  // World point at (theta, phi, height h along the white normal).
  Eigen::Vector3d pointAt(double th, double phi, double h) const {
    const Eigen::Vector2d m = offsetProfile(th, h);
    return options.centre + Eigen::Vector3d(m.x() * std::cos(phi), m.x() * std::sin(phi), m.y());
  }

  // --- the fused sulcus (options.fusedFundus >= 0; header comment, "Fused variant") ---
  bool fused() const { return options.fusedFundus >= 0; }
  double fusedTheta() const { return fundusTheta(options.fusedFundus); }  // theta_j of the fused fundus
  // t(theta): the thickness of the untrimmed offset (options.thickness everywhere when not fused).
  double thicknessAt(double th) const {
    if (!fused()) return t();
    const double x = std::abs(th - fusedTheta()) / (options.fusedHalfWidthDeg * M_PI / 180);
    if (x >= 1) return t();
    return t() + (options.fusedThickness - t()) * (1 - x * x * x * (10 - 15 * x + 6 * x * x));
  }
  double maxThickness() const { return fused() ? std::max(t(), options.fusedThickness) : t(); }
  // The untrimmed offset white + t(theta) n in (rho, z), and its polar angle.
  Eigen::Vector2d thickOffset(double th) const { return offsetProfile(th, thicknessAt(th)); }
  double thickOffsetPolar(double th) const {
    const Eigen::Vector2d q = thickOffset(th);
    return std::atan2(q.x(), q.y());
  }
  // White parameter theta_c < theta_j whose offset meets the midline cone (the upper bank's end; the lower
  // bank's is 2 theta_j - theta_c); the crease circle there; the concave meridian radius at fundus j (where
  // the white's normals near the fundus meet the cone).  Set by makeAnatomyPhantom when fused.
  double fusedCreaseTheta = 0;
  PhantomCircle fusedCrease;
  double fusedFundusRadius = 0;
  // White points of the two banks of the fused fundus: between its neighbouring crests.
  bool inFusedBanks(double th) const { return fused() && std::abs(th - fusedTheta()) < M_PI / (2 * N()); }
  // Distance along the white's outward normal at theta to the midline cone (polar angle theta_j); +inf off
  // the banks or where the normal ray misses the cone's half-line; at the fundus itself (whose normal lies
  // in the cone) the limit, fusedFundusRadius (the neighbouring normals meet the cone at the focal circle).
  double midlineHeight(double th) const {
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
  double fusedHeight(double th) const {
    return fused() ? std::min(thicknessAt(th), midlineHeight(th) - 0.5 * options.fusedGap) : t();
  }
  // Distance along the white's outward normal at theta to the (fused) pial surface: t(theta) on the trimmed
  // banks' kept parts (theta <= theta_c or >= 2 theta_j - theta_c), and across [theta_c, 2 theta_j - theta_c]
  // (normals that cross the cone before reaching their own offset) the hit on the other bank's kept part,
  // solved on the analytic profile.  t when not fused.
  double pialHeight(double th) const {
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

  // White meridian arc from the north pole to theta (mm), and of the offset at height h.
  double arc(double th, double h = 0) const {
    th = std::clamp(th, 0.0, M_PI);
    const int n = static_cast<int>(arcTable_.size()) - 1;
    const double step = M_PI / n;
    const int i = std::min(n - 1, static_cast<int>(th / step));
    return arcTable_[i] + integrateSpeed(i * step, th) + h * normalAngle(th);
  }
  // Inverse of arc(., h) (it is increasing while 1 + h kappa > 0).
  double thetaOfArc(double s, double h = 0) const {
    double lo = 0, hi = M_PI;
    const double total = arc(M_PI, h);
    s = std::clamp(s, 0.0, total);
    double th = s / total * M_PI;
    for (int it = 0; it < 100; ++it) {
      const double f = arc(th, h) - s;
      if (f > 0)
        hi = th;
      else
        lo = th;
      if (std::abs(f) < 1e-12) break;
      const double speed = speedAt(th, h);
      double next = th - f / speed;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      th = next;
      if (hi - lo < 1e-15) break;
    }
    return th;
  }

  // --- truth queries ---
  bool inMedialWall(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d q = p - options.centre;
    if (std::hypot(q.x(), q.y()) == 0) return false;
    const double phi = std::atan2(q.y(), q.x());  // (-pi, pi]
    return std::abs(std::abs(phi) - M_PI) <= options.wedgeHalfAngleDeg * M_PI / 180.0 + 1e-12;
  }
  // The white foot of p, searched for heights in [hMin, hMax] (default: the atlas shell).
  PhantomFoot footOf(const Eigen::Vector3d& p) const {
    return footOf(p, -options.atlasInside, maxThickness() + options.atlasOutside);
  }
  PhantomFoot footOf(const Eigen::Vector3d& p, double hMin, double hMax) const {
    const Eigen::Vector3d q = p - options.centre;
    const Eigen::Vector2d m(std::hypot(q.x(), q.y()), q.z());
    PhantomFoot best;
    best.phi = std::atan2(q.y(), q.x());
    // (m - P) . P' vanishes at every foot; the feet with |h| below the focal
    // distances lie within a few hundredths of a radian of m's polar angle.
    auto g = [&](double th) {
      const double rr = r(th), d = dr(th);
      const Eigen::Vector2d er(std::sin(th), std::cos(th)), et(std::cos(th), -std::sin(th));
      return (m - rr * er).dot(d * er + rr * et);
    };
    const double thq = std::atan2(m.x(), m.y());
    const double window =
        std::min(M_PI, 1.5 * std::max(std::abs(hMin), std::abs(hMax)) / std::max(1.0, m.norm()) + 0.02);
    const int steps = std::max(8, static_cast<int>(std::ceil(2 * window / 0.01)));
    const double a0 = std::max(0.0, thq - window), a1 = std::min(M_PI, thq + window);
    double bestAbs = 1e300;
    auto consider = [&](double th) {
      const double h = (m - profile(th)).dot(normal2(th));
      if (h < hMin - 1e-9 || h > hMax + 1e-9 || std::abs(h) >= bestAbs) return;
      bestAbs = std::abs(h);
      best.found = true;
      best.theta = th;
      best.height = h;
    };
    double x0 = a0, g0 = g(a0);
    if (g0 == 0) consider(a0);
    for (int k = 1; k <= steps; ++k) {
      const double x1 = a0 + (a1 - a0) * k / steps, g1 = g(x1);
      if (g1 == 0)
        consider(x1);
      else if ((g0 < 0) != (g1 < 0) && g0 != 0) {
        double lo = x0, hi = x1, glo = g0;
        for (int it = 0; it < 60 && hi - lo > 1e-15; ++it) {
          const double mid = 0.5 * (lo + hi), gm = g(mid);
          if ((gm < 0) == (glo < 0)) {
            lo = mid;
            glo = gm;
          } else
            hi = mid;
        }
        consider(0.5 * (lo + hi));
      }
      x0 = x1;
      g0 = g1;
    }
    return best;
  }
  // Gyrus id 1..N+1 of white parameter theta (borders at the fundi).
  int gyrusOfTheta(double th) const {
    int g = 1;
    for (int j = 0; j < N(); ++j)
      if (th > fundusTheta(j)) ++g;
    return g;
  }
  // The analytic gyrus of a point of either surface (or of the shell): 0 in
  // the medial wall, -1 when p has no foot in the shell, else 1..N+1.
  // Fused: a point whose foot lies on the fused fundus's banks belongs to the gyrus on its side of the
  // midline cone (the border between gyri j + 1 and j + 2 in the shell; beyond the focal distance the foot
  // of smallest |h| may lie on the other bank).
  int gyrusAt(const Eigen::Vector3d& p) const {
    if (inMedialWall(p)) return 0;
    const PhantomFoot f = footOf(p);
    if (!f.found) return -1;
    if (inFusedBanks(f.theta)) return options.fusedFundus + (polarAngleOf(p) > fusedTheta() ? 2 : 1);
    return gyrusOfTheta(f.theta);
  }
  double polarAngleOf(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d q = p - options.centre;
    return std::atan2(std::hypot(q.x(), q.y()), q.z());
  }
  // Which slope of its gyrus p lies on: -1 superior to the crest (smaller
  // theta), +1 inferior, 0 exactly on it (the north cap is all +1, the south
  // cap all -1); 0 also for points without a foot.
  int slopeAt(const Eigen::Vector3d& p) const {
    const PhantomFoot f = footOf(p);
    if (!f.found) return 0;
    if (inFusedBanks(f.theta)) return polarAngleOf(p) > fusedTheta() ? -1 : 1;  // as gyrusAt
    const double c = crestTheta(gyrusOfTheta(f.theta) - 1);
    return f.theta > c ? 1 : f.theta < c ? -1 : 0;
  }
  // Distance (mm) from p to the nearest fundus circle of a surface (full
  // circles: the folds continue through the medial wall).
  double distanceToFundus(const Eigen::Vector3d& p, PhantomSurface s) const {
    double d = 1e300;
    for (const PhantomCircle& c : fundi[index(s)]) d = std::min(d, distanceToCircle(p, c));
    return d;
  }
  // Geodesic distance (mm) on surface s from p (a point of that surface)
  // to the nearest fundus circle: the meridian arc between p's parallel and
  // the fundus's (meridians are geodesics orthogonal to the parallels).
  // Negative when p has no foot.  Fused: valid on the white only (the pial's meridians are not the
  // constant offsets this measures on).
  double geodesicDistanceToFundus(const Eigen::Vector3d& p, PhantomSurface s) const {
    const PhantomFoot f = footOf(p);
    if (!f.found) return -1;
    const double h = s == PhantomSurface::White ? 0 : t(), at = arc(f.theta, h);
    double d = 1e300;
    for (int j = 0; j < N(); ++j) d = std::min(d, std::abs(at - arc(fundusTheta(j), h)));
    return d;
  }
  // Index j of the nearest fundus circle.
  int nearestFundus(const Eigen::Vector3d& p, PhantomSurface s) const {
    int best = 0;
    for (int j = 1; j < N(); ++j)
      if (distanceToCircle(p, fundi[index(s)][j]) < distanceToCircle(p, fundi[index(s)][best])) best = j;
    return best;
  }
  // Distance from p to the crest circle of gyrus `gyrus` (1..N+1; the caps'
  // crests are the poles).
  double distanceToCrest(const Eigen::Vector3d& p, int gyrus, PhantomSurface s) const {
    return distanceToCircle(p, crests[index(s)][gyrus - 1]);
  }
  double distanceToCircle(const Eigen::Vector3d& p, const PhantomCircle& c) const {
    const Eigen::Vector3d q = p - options.centre;
    return std::hypot(std::hypot(q.x(), q.y()) - c.rho, p.z() - c.z);
  }
  // Per white vertex v (and pial vertex v when not fused: it is the column end of white
  // vertex v): the analytic gyrus (0 in the medial wall) and slope.
  std::vector<int> vertexGyri() const {
    std::vector<int> g(vertexTheta.size());
    for (size_t v = 0; v < g.size(); ++v)
      g[v] = inMedialWall(white.vertices[v]) ? 0 : gyrusOfTheta(vertexTheta[v]);
    return g;
  }
  std::vector<int> vertexSlopes() const {
    std::vector<int> sl(vertexTheta.size());
    for (size_t v = 0; v < sl.size(); ++v) {
      const double c = crestTheta(gyrusOfTheta(vertexTheta[v]) - 1);
      sl[v] = vertexTheta[v] > c ? 1 : vertexTheta[v] < c ? -1 : 0;
    }
    return sl;
  }
  // Per pial vertex: the gyrus of its bank (0 in the medial wall).
  std::vector<int> pialVertexGyri() const {
    std::vector<int> g(pialVertexTheta.size());
    for (size_t v = 0; v < g.size(); ++v)
      g[v] = inMedialWall(pial.vertices[v]) ? 0 : gyrusOfTheta(pialVertexTheta[v]);
    return g;
  }
  // The analytic column end (on the pial surface) of a point of the white
  // surface: its normal ray's hit with the pial, pialHeight (for white vertex v
  // it is pial.vertices[v] when not fused).  Fused, the normal ray near the
  // fundus ends on the other bank: the column the Laplace method cannot give.
  Eigen::Vector3d columnEnd(const Eigen::Vector3d& whitePoint) const {
    const PhantomFoot f = footOf(whitePoint, -1, 1);
    return pointAt(f.theta, f.phi, pialHeight(f.theta));
  }
  // The atlas label index of a point (what the atlas holds at a voxel centre).
  int atlasLabelAt(const Eigen::Vector3d& p) const {
    if (inMedialWall(p)) return 0;
    const PhantomFoot f = footOf(p);
    if (!f.found) return 0;
    const double s = arc(f.theta);
    int g = 1;
    for (int j = 0; j < N(); ++j)
      if (s > arc(fundusTheta(j)) + options.atlasShift) ++g;
    return 2 * g;
  }
  double fundusTheta(int j) const { return (2 * j + 1) * M_PI / (2 * N()); }
  double crestTheta(int j) const { return j * M_PI / N(); }
  static int index(PhantomSurface s) { return s == PhantomSurface::White ? 0 : 1; }

  // Filled by makeAnatomyPhantom: white arc at theta = i pi / M.
  std::vector<double> arcTable_;
  double speedAt(double th, double h) const {  // d arc(th, h) / d theta
    const double rr = r(th), d = dr(th), dd = -4.0 * N() * N() * A() * std::cos(2 * N() * th);
    const double q = rr * rr + d * d;
    return std::sqrt(q) + h * (rr * rr + 2 * d * d - rr * dd) / q;
  }
  double integrateSpeed(double a, double b) const {  // Gauss-Legendre, 5 points
    static const double x[5] = {-0.9061798459386640, -0.5384693101056831, 0, 0.5384693101056831,
                                0.9061798459386640};
    static const double w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                0.4786286704993665, 0.2369268850561891};
    const double c = 0.5 * (a + b), half = 0.5 * (b - a);
    double sum = 0;
    for (int k = 0; k < 5; ++k) sum += w[k] * speedAt(c + half * x[k], 0);
    return sum * half;
  }
};

namespace phantom_detail {

// Class I geodesic sphere of frequency n: every icosahedron face split into
// n^2 triangles, points projected to the unit sphere (Kenner, Geodesic Math
// and How to Use It, 1976: method 1); vertices on shared
// edges are keyed by their barycentric weights so they are made once.
inline TriangleMesh geodesicSphere(int n) {
  const double p = (1 + std::sqrt(5.0)) / 2;
  const std::vector<Eigen::Vector3d> ico = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0},
                                            {0, -1, p}, {0, 1, p}, {0, -1, -p}, {0, 1, -p},
                                            {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  // A generic turn, so that no vertex lies on the phantom's fundus or crest
  // circles by the icosahedron's symmetry (their gyrus would be a tie).
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  TriangleMesh m;
  std::map<std::array<int, 4>, int> shared;  // (u, wu, v, wv) with u < v, or (u, n, -1, 0) for a corner
  for (const auto& f : faces) {
    const int c[3] = {f[0], f[1], f[2]};
    std::vector<int> id((n + 1) * (n + 2) / 2);
    auto at = [&](int i, int j) -> int& { return id[j * (n + 1) - j * (j - 1) / 2 + i]; };
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i + j <= n; ++i) {
        const int w[3] = {n - i - j, i, j};
        std::vector<std::pair<int, int>> nz;
        for (int k = 0; k < 3; ++k)
          if (w[k]) nz.push_back({c[k], w[k]});
        std::sort(nz.begin(), nz.end());
        const int v = static_cast<int>(m.vertices.size());
        if (nz.size() < 3) {
          const std::array<int, 4> key =
              nz.size() == 1 ? std::array<int, 4>{nz[0].first, n, -1, 0}
                             : std::array<int, 4>{nz[0].first, nz[0].second, nz[1].first, nz[1].second};
          const auto [it, made] = shared.emplace(key, v);
          if (!made) {
            at(i, j) = it->second;
            continue;
          }
        }
        Eigen::Vector3d x = Eigen::Vector3d::Zero();
        for (int k = 0; k < 3; ++k) x += w[k] * ico[c[k]];
        m.vertices.push_back(turn * x.normalized());
        at(i, j) = v;
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i + j < n; ++i) {
        m.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        if (i + j + 1 < n) m.triangles.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
  return m;
}

// The fused pial (header comment, "Fused variant"): a surface of revolution
// meshed in rings of latitude along its kept meridian profile, arc-uniform
// on each bank, one ring exactly on the crease so that no triangle cuts its
// corner; each ring has about 2 pi rho / targetEdge vertices (at least 6) at
// a generic phase, rings targetEdge sqrt(3) / 2 apart, consecutive rings
// zipped (the next triangle takes the ring whose next vertex comes first in
// azimuth), fans at the poles.  Counter-clockwise seen from outside: north
// ring a, south ring b: (a_i, b_k, a_i+1) and (a_i, b_k, b_k+1).
inline TriangleMesh fusedPialMesh(const AnatomyPhantom& ph, std::vector<double>& vertexTheta,
                                  std::vector<double>& vertexPhi) {
  const double tj = ph.fusedTheta(), tc = ph.fusedCreaseTheta, e = ph.options.targetEdge;
  const double spacing = e * std::sqrt(3.0) / 2;
  // Rings' white parameters: the upper bank theta in (0, theta_c], the lower [2 theta_j - theta_c, pi).
  std::vector<double> ringTheta;
  for (int bank = 0; bank < 2; ++bank) {
    const double a = bank == 0 ? 0 : 2 * tj - tc, b = bank == 0 ? tc : M_PI;
    const int M = 40000;
    std::vector<double> s(M + 1, 0.0);
    for (int i = 0; i < M; ++i)
      s[i + 1] =
          s[i] + (ph.thickOffset(a + (b - a) * (i + 1) / M) - ph.thickOffset(a + (b - a) * i / M)).norm();
    const int K = std::max(2, static_cast<int>(std::lround(s[M] / spacing)));
    for (int k = bank == 0 ? 1 : 0; k <= (bank == 0 ? K : K - 1); ++k) {
      if (bank == 1 && k == 0) continue;  // the crease ring is the upper bank's last
      const double target = s[M] * k / K;
      const int i = std::min<int>(M - 1, std::upper_bound(s.begin(), s.end(), target) - s.begin() - 1);
      const double f = s[i + 1] > s[i] ? (target - s[i]) / (s[i + 1] - s[i]) : 0;
      ringTheta.push_back(a + (b - a) * (i + f) / M);
    }
  }
  TriangleMesh m;
  auto add = [&](double th, double phi) {
    const Eigen::Vector2d q = ph.thickOffset(th);
    m.vertices.push_back(ph.options.centre +
                         Eigen::Vector3d(q.x() * std::cos(phi), q.x() * std::sin(phi), q.y()));
    return static_cast<int>(m.vertices.size()) - 1;
  };
  std::vector<double> thetas, phis;
  auto vertex = [&](double th, double phi) {
    thetas.push_back(th);
    phis.push_back(phi);
    return add(th, phi);
  };
  const int north = vertex(0, 0);
  std::vector<std::vector<int>> rings;
  std::vector<std::vector<double>> ringPhi;
  for (size_t k = 0; k < ringTheta.size(); ++k) {
    const double rho = ph.thickOffset(ringTheta[k]).x();
    const int n = std::max(6, static_cast<int>(std::lround(2 * M_PI * rho / e)));
    const double golden = 0.6180339887498949 * (k + 1);
    const double phase = 2 * M_PI / n * (golden - std::floor(golden)) + 0.1234567;
    rings.emplace_back();
    ringPhi.emplace_back();
    for (int i = 0; i < n; ++i) {
      const double phi = std::remainder(phase + 2 * M_PI * i / n, 2 * M_PI);
      rings.back().push_back(vertex(ringTheta[k], phi));
      ringPhi.back().push_back(phase + 2 * M_PI * i / n);  // unwrapped, increasing
    }
  }
  const int south = vertex(M_PI, 0);
  const std::vector<int>& first = rings.front();
  for (size_t i = 0; i < first.size(); ++i)
    m.triangles.push_back({north, first[i], first[(i + 1) % first.size()]});
  for (size_t k = 0; k + 1 < rings.size(); ++k) {
    const std::vector<int>&a = rings[k], &b = rings[k + 1];
    const std::vector<double>&pa = ringPhi[k], &pb = ringPhi[k + 1];
    const size_t na = a.size(), nb = b.size();
    size_t i = 0, j = 0;
    while (i < na || j < nb) {
      const double nextA = i < na ? (i + 1 < na ? pa[i + 1] : pa[0] + 2 * M_PI) : HUGE_VAL;
      const double nextB = j < nb ? (j + 1 < nb ? pb[j + 1] : pb[0] + 2 * M_PI) : HUGE_VAL;
      if (nextA <= nextB) {
        m.triangles.push_back({a[i % na], b[j % nb], a[(i + 1) % na]});
        ++i;
      } else {
        m.triangles.push_back({a[i % na], b[j % nb], b[(j + 1) % nb]});
        ++j;
      }
    }
  }
  const std::vector<int>& last = rings.back();
  for (size_t i = 0; i < last.size(); ++i)
    m.triangles.push_back({last[i], south, last[(i + 1) % last.size()]});
  vertexTheta = thetas;
  vertexPhi = phis;
  return m;
}

}  // namespace phantom_detail

// Why the options cannot make a simple phantom, or ok.
inline Status validatePhantomOptions(const PhantomOptions& o) {
  if (!(o.radius > 0) || !(o.amplitude >= 0) || o.amplitude >= 0.5 * o.radius)
    return Status::fail("phantom: need radius > 0 and 0 <= amplitude < radius / 2");
  if (o.fundi < 1 || o.fundi > 40) return Status::fail("phantom: fundi must be in 1..40");
  if (!(o.thickness > 0) || !(o.targetEdge > 0) || !(o.voxelSize > 0) || !(o.atlasInside >= 0) ||
      !(o.atlasOutside >= 0) || !(o.atlasShift >= 0))
    return Status::fail("phantom: thickness, targetEdge, voxelSize must be > 0 and the atlas margins >= 0");
  if (!(o.wedgeHalfAngleDeg >= 0 && o.wedgeHalfAngleDeg < 90))
    return Status::fail("phantom: wedgeHalfAngleDeg must be in [0, 90)");
  if (o.fusedFundus < -1 || o.fusedFundus >= o.fundi)
    return Status::fail("phantom: fusedFundus must be -1 (none) or a fundus 0..fundi-1");
  if (o.fusedFundus >= 0 && (!(o.fusedThickness > o.thickness) || !(o.fusedHalfWidthDeg > 0) ||
                             !(o.fusedHalfWidthDeg < 180.0 / o.fundi) || !(o.fusedGap >= 0)))
    return Status::fail(
        "phantom: fused: need fusedThickness > thickness, 0 < fusedHalfWidthDeg < 180 / fundi, fusedGap >= "
        "0");
  return Status::ok();
}

inline AnatomyPhantom makeAnatomyPhantom(const PhantomOptions& options = {}) {
  AnatomyPhantom ph;
  ph.options = options;
  if (Status s = validatePhantomOptions(options); !s) {
    ph.status = s;
    return ph;
  }
  const int N = options.fundi, G = N + 1;
  const double t = options.thickness;

  // Principal curvatures of the white (meridian: d beta / ds; parallel:
  // n_rho / rho, by Meusnier), sampled finely: the offsets to the shell's
  // heights are simple only while 1 + h kappa > 0 everywhere.
  double kMin = 0, kMax = 0;
  for (int i = 1; i < 20000; ++i) {
    const double th = M_PI * i / 20000;
    const double rr = ph.r(th), d = ph.dr(th);
    const double km = ph.speedAt(th, 1) - ph.speedAt(th, 0);  // (d beta / d theta)
    const double kMer = km / std::hypot(rr, d);
    const double kPar = ph.normal2(th).x() / ph.profile(th).x();
    kMin = std::min({kMin, kMer, kPar});
    kMax = std::max({kMax, kMer, kPar});
  }
  ph.minConcaveRadius = kMin < 0 ? -1 / kMin : 1e300;
  const double hOut = t + options.atlasOutside, hIn = options.atlasInside;
  if (hOut * -kMin >= 0.9 || hIn * kMax >= 0.9) {
    char msg[200];
    std::snprintf(
        msg, sizeof msg,
        "phantom: thickness + atlasOutside = %.3g mm must stay below 0.9 of the smallest concave radius "
        "%.3g mm (and atlasInside below 0.9 of the smallest convex one)",
        hOut, ph.minConcaveRadius);
    ph.status = Status::fail(msg);
    return ph;
  }

  // The fused sulcus: the upper bank's offset white + t(theta) n first meets the cone at theta_c (it
  // crosses it there, the swallowtail's double point, when t(theta_j) exceeds the focal distance r^2 /
  // (r'' - r) at the fundus); the kept profile must then be star-shaped about the centre (polar angle
  // strictly increasing: simple, and the surface of revolution embedded) and outside the white.
  auto failWith = [&](const std::string& msg) {
    ph.status = Status::fail(msg);
    return ph;
  };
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

  const int M = 4096;
  ph.arcTable_.assign(M + 1, 0.0);
  for (int i = 0; i < M; ++i)
    ph.arcTable_[i + 1] = ph.arcTable_[i] + ph.integrateSpeed(M_PI * i / M, M_PI * (i + 1) / M);

  // Circles.
  auto circle = [&](double th, double h) {
    const Eigen::Vector2d m = ph.offsetProfile(th, h);
    return PhantomCircle{th, std::abs(m.x()) < 1e-12 ? 0.0 : m.x(), options.centre.z() + m.y()};
  };
  // (On the pial: the white circle's normal ray's hit, pialHeight; the fused fundus's is the crease.)
  for (int s = 0; s < 2; ++s) {
    auto h = [&](double th) { return s == 0 ? 0.0 : ph.pialHeight(th); };
    for (int j = 0; j < N; ++j) ph.fundi[s].push_back(circle(ph.fundusTheta(j), h(ph.fundusTheta(j))));
    for (int j = 0; j <= N; ++j) ph.crests[s].push_back(circle(ph.crestTheta(j), h(ph.crestTheta(j))));
    for (int j = 0; j < N; ++j) {
      const double th = ph.thetaOfArc(ph.arc(ph.fundusTheta(j)) + options.atlasShift);
      ph.atlasBorders[s].push_back(circle(th, h(th)));
    }
  }
  // Fold depth: the fundus below the convex hull.  Through the fundus the
  // meridian section is mirror-symmetric, so the nearest hull point is along
  // the fundus's radial direction u; the hull's support value there is the
  // largest P . u over the section (the bitangent touches the crests' flanks).
  // Fused: at a fundus that is not the fused one, over the fused pial's kept profile (the trimmed part's
  // offset points lie inside it).
  for (int s = 0; s < 2; ++s) {
    const double th0 = ph.fundusTheta(options.fusedFundus == 0 && N > 1 ? 1 : 0);
    const Eigen::Vector2d u(std::sin(th0), std::cos(th0));
    auto support = [&](double th) {
      if (s == 0) return ph.profile(th).dot(u);
      if (ph.fused() && std::abs(th - ph.fusedTheta()) < ph.fusedTheta() - ph.fusedCreaseTheta)
        th = th < ph.fusedTheta() ? ph.fusedCreaseTheta : 2 * ph.fusedTheta() - ph.fusedCreaseTheta;
      return ph.thickOffset(th).dot(u);
    };
    const int samples = 20000;
    int best = 0;
    for (int i = 1; i <= samples; ++i)
      if (support(M_PI * i / samples) > support(M_PI * best / samples)) best = i;
    double a = M_PI * std::max(0, best - 1) / samples, b = M_PI * std::min(samples, best + 1) / samples;
    for (int it = 0; it < 100; ++it) {  // golden section on the unimodal bracket
      const double c = b - 0.618033988749895 * (b - a), d = a + 0.618033988749895 * (b - a);
      if (support(c) > support(d))
        b = d;
      else
        a = c;
    }
    ph.foldDepth[s] = support(0.5 * (a + b)) - support(th0);
  }

  // Gyri and the table.
  for (int g = 1; g <= G; ++g) {
    PhantomGyrus gy;
    gy.id = g;
    gy.atlasIndex = 2 * g;
    const int third = (3 * (g - 1)) / G;  // 0 top, 1 middle, 2 bottom
    gy.group = third == 0 ? 2 : third == 1 ? 6 : 8;
    gy.atlasCode = gy.group * 1000 + 10 * g + 2;
    gy.name = "Phantom_G" + std::to_string(g) + "_R";
    ph.tableText += std::to_string(gy.atlasIndex) + " " + gy.name + " " + std::to_string(gy.atlasCode) + "\n";
    ph.table.labels[gy.atlasIndex] = AtlasLabel{gy.atlasIndex, gy.name, gy.atlasCode};
    ph.gyri.push_back(gy);
  }

  // Meshes: the mid-surface's meridian arc is spread uniformly over the
  // sphere's polar angle, which balances the white's stretch at the fundi
  // against the pial's at the crests.
  const double hMid = 0.5 * t, total = ph.arc(M_PI, hMid);
  const double rhoEff = std::sqrt(total / M_PI * options.radius);
  // (1.24: the measured mean edge of this map at frequency n is ~rhoEff / n / 1.24 at the defaults.)
  const int freq = std::max(2, static_cast<int>(std::lround(1.24 * rhoEff / options.targetEdge)));
  TriangleMesh sphere = phantom_detail::geodesicSphere(freq);
  ph.white.triangles = sphere.triangles;
  ph.pial.triangles = sphere.triangles;
  ph.white.vertices.resize(sphere.vertices.size());
  ph.pial.vertices.resize(sphere.vertices.size());
  for (size_t v = 0; v < sphere.vertices.size(); ++v) {
    const Eigen::Vector3d& u = sphere.vertices[v];
    const double th0 = std::atan2(std::hypot(u.x(), u.y()), u.z()), phi = std::atan2(u.y(), u.x());
    const double th = ph.thetaOfArc(th0 / M_PI * total, hMid);
    ph.vertexTheta.push_back(th);
    ph.vertexPhi.push_back(phi);
    ph.white.vertices[v] = ph.pointAt(th, phi, 0);
    ph.pial.vertices[v] = ph.pointAt(th, phi, t);
  }
  ph.pialVertexTheta = ph.vertexTheta;
  ph.pialVertexPhi = ph.vertexPhi;
  if (ph.fused()) {
    ph.pial = phantom_detail::fusedPialMesh(ph, ph.pialVertexTheta, ph.pialVertexPhi);
    if (Status s = validateTriangleMesh(ph.pial); !s)
      return failWith("phantom: fused pial mesh: " + s.message());
  }

  // Atlas.
  const double v = options.voxelSize, extent = options.radius + options.amplitude + hOut + 2 * v;
  const Eigen::Vector3d lo = ((options.centre.array() - extent) / v).floor() * v;
  const int n = static_cast<int>(std::ceil(2 * extent / v)) + 2;
  Eigen::Matrix4d affine = Eigen::Matrix4d::Identity();
  affine.block<3, 3>(0, 0) *= v;
  affine.block<3, 1>(0, 3) = lo;
  ph.atlas = LabelVolume({n, n, n}, affine, 0);
  std::vector<double> borderArc(N);
  for (int j = 0; j < N; ++j) borderArc[j] = ph.arc(ph.fundusTheta(j)) + options.atlasShift;
  // Rays from the centre cross the shell within these radii (normals tilt
  // at most atan(max|r'| / min r) from the ray).
  const double tilt = std::atan(2.0 * N * options.amplitude / (options.radius - options.amplitude));
  const double below = hIn / std::cos(tilt) + 2 * v, above = hOut / std::cos(tilt) + 2 * v;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d p = ph.atlas.worldOf(i, j, k), q = p - options.centre;
        const double rq = q.norm();
        const double rw = ph.r(std::atan2(std::hypot(q.x(), q.y()), q.z()));
        if (rq < rw - below || rq > rw + above || ph.inMedialWall(p)) continue;
        const PhantomFoot f = ph.footOf(p, -hIn, hOut);
        if (!f.found) continue;
        const double s = ph.arc(f.theta);
        int g = 1;
        for (int b = 0; b < N; ++b)
          if (s > borderArc[b]) ++g;
        ph.atlas.at(i, j, k) = 2 * g;
      }
  return ph;
}

}  // namespace bf::test
