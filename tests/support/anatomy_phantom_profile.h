// The folded anatomy phantom's record and its analytic profile: the options,
// the result types, and the closed forms of the white surface (radius,
// normal, offsets, meridian arc) that every other part of the phantom is
// computed from.  The truth queries and the fused variant are members
// declared here and defined in anatomy_phantom_truth.h and
// anatomy_phantom_fused.h; include anatomy_phantom.h to use the phantom.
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
// The arc is tabulated at 4096 polar angles (tabulateArc; Gauss-Legendre,
// 5 points, on each interval) so that arc() integrates one interval only.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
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
  // The fused sulcus (anatomy_phantom_fused.h): fundus `fusedFundus` (0..N-1; -1 none) gets thickness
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

  // --- the fused sulcus (anatomy_phantom_fused.h) ---
  bool fused() const;
  double fusedTheta() const;
  double thicknessAt(double th) const;
  double maxThickness() const;
  Eigen::Vector2d thickOffset(double th) const;
  double thickOffsetPolar(double th) const;
  bool inFusedBanks(double th) const;
  double midlineHeight(double th) const;
  double fusedHeight(double th) const;
  double pialHeight(double th) const;
  // White parameter theta_c < theta_j whose offset meets the midline cone (the upper bank's end; the lower
  // bank's is 2 theta_j - theta_c); the crease circle there; the concave meridian radius at fundus j (where
  // the white's normals near the fundus meet the cone).  Set by makeAnatomyPhantom when fused.
  double fusedCreaseTheta = 0;
  PhantomCircle fusedCrease;
  double fusedFundusRadius = 0;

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

  double fundusTheta(int j) const { return (2 * j + 1) * M_PI / (2 * N()); }
  double crestTheta(int j) const { return j * M_PI / N(); }
  static int index(PhantomSurface s) { return s == PhantomSurface::White ? 0 : 1; }

  // --- truth queries (anatomy_phantom_truth.h) ---
  bool inMedialWall(const Eigen::Vector3d& p) const;
  PhantomFoot footOf(const Eigen::Vector3d& p) const;
  PhantomFoot footOf(const Eigen::Vector3d& p, double hMin, double hMax) const;
  int gyrusOfTheta(double th) const;
  int gyrusAt(const Eigen::Vector3d& p) const;
  double polarAngleOf(const Eigen::Vector3d& p) const;
  int slopeAt(const Eigen::Vector3d& p) const;
  double distanceToFundus(const Eigen::Vector3d& p, PhantomSurface s) const;
  double geodesicDistanceToFundus(const Eigen::Vector3d& p, PhantomSurface s) const;
  int nearestFundus(const Eigen::Vector3d& p, PhantomSurface s) const;
  double distanceToCrest(const Eigen::Vector3d& p, int gyrus, PhantomSurface s) const;
  double distanceToCircle(const Eigen::Vector3d& p, const PhantomCircle& c) const;
  std::vector<int> vertexGyri() const;
  std::vector<int> vertexSlopes() const;
  std::vector<int> pialVertexGyri() const;
  Eigen::Vector3d columnEnd(const Eigen::Vector3d& whitePoint) const;
  int atlasLabelAt(const Eigen::Vector3d& p) const;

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

// Fails when the offsets to the atlas shell's heights are not simple (the
// phantom's truth would be ambiguous there); sets minConcaveRadius.
inline Status checkShellCurvature(AnatomyPhantom& ph) {
  const PhantomOptions& options = ph.options;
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
    return Status::fail(msg);
  }
  return Status::ok();
}

// arcTable_: the white's meridian arc at theta = i pi / 4096 (arc() integrates on from the entry below).
inline void tabulateArc(AnatomyPhantom& ph) {
  const int M = 4096;
  ph.arcTable_.assign(M + 1, 0.0);
  for (int i = 0; i < M; ++i)
    ph.arcTable_[i + 1] = ph.arcTable_[i] + ph.integrateSpeed(M_PI * i / M, M_PI * (i + 1) / M);
}

}  // namespace phantom_detail

}  // namespace bf::test
