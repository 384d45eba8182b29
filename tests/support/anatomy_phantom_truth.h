// The folded anatomy phantom's truth queries: what the anatomy stage should
// find on the phantom's meshes (gyrus, slope, feet, distances to the fundus
// and crest circles, column ends, atlas labels), answered from the analytic
// profile, and the circles and fold depths makeAnatomyPhantom records.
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
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "anatomy_phantom_fused.h"
#include "anatomy_phantom_profile.h"

namespace bf::test {

inline bool AnatomyPhantom::inMedialWall(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = p - options.centre;
  if (std::hypot(q.x(), q.y()) == 0) return false;
  const double phi = std::atan2(q.y(), q.x());  // (-pi, pi]
  return std::abs(std::abs(phi) - M_PI) <= options.wedgeHalfAngleDeg * M_PI / 180.0 + 1e-12;
}
// The white foot of p, searched for heights in [hMin, hMax] (default: the atlas shell).
inline PhantomFoot AnatomyPhantom::footOf(const Eigen::Vector3d& p) const {
  return footOf(p, -options.atlasInside, maxThickness() + options.atlasOutside);
}
inline PhantomFoot AnatomyPhantom::footOf(const Eigen::Vector3d& p, double hMin, double hMax) const {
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
inline int AnatomyPhantom::gyrusOfTheta(double th) const {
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
inline int AnatomyPhantom::gyrusAt(const Eigen::Vector3d& p) const {
  if (inMedialWall(p)) return 0;
  const PhantomFoot f = footOf(p);
  if (!f.found) return -1;
  if (inFusedBanks(f.theta)) return options.fusedFundus + (polarAngleOf(p) > fusedTheta() ? 2 : 1);
  return gyrusOfTheta(f.theta);
}
inline double AnatomyPhantom::polarAngleOf(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = p - options.centre;
  return std::atan2(std::hypot(q.x(), q.y()), q.z());
}
// Which slope of its gyrus p lies on: -1 superior to the crest (smaller
// theta), +1 inferior, 0 exactly on it (the north cap is all +1, the south
// cap all -1); 0 also for points without a foot.
inline int AnatomyPhantom::slopeAt(const Eigen::Vector3d& p) const {
  const PhantomFoot f = footOf(p);
  if (!f.found) return 0;
  if (inFusedBanks(f.theta)) return polarAngleOf(p) > fusedTheta() ? -1 : 1;  // as gyrusAt
  const double c = crestTheta(gyrusOfTheta(f.theta) - 1);
  return f.theta > c ? 1 : f.theta < c ? -1 : 0;
}
// Distance (mm) from p to the nearest fundus circle of a surface (full
// circles: the folds continue through the medial wall).
inline double AnatomyPhantom::distanceToFundus(const Eigen::Vector3d& p, PhantomSurface s) const {
  double d = 1e300;
  for (const PhantomCircle& c : fundi[index(s)]) d = std::min(d, distanceToCircle(p, c));
  return d;
}
// Geodesic distance (mm) on surface s from p (a point of that surface)
// to the nearest fundus circle: the meridian arc between p's parallel and
// the fundus's (meridians are geodesics orthogonal to the parallels).
// Negative when p has no foot.  Fused: valid on the white only (the pial's meridians are not the
// constant offsets this measures on).
inline double AnatomyPhantom::geodesicDistanceToFundus(const Eigen::Vector3d& p, PhantomSurface s) const {
  const PhantomFoot f = footOf(p);
  if (!f.found) return -1;
  const double h = s == PhantomSurface::White ? 0 : t(), at = arc(f.theta, h);
  double d = 1e300;
  for (int j = 0; j < N(); ++j) d = std::min(d, std::abs(at - arc(fundusTheta(j), h)));
  return d;
}
// Index j of the nearest fundus circle.
inline int AnatomyPhantom::nearestFundus(const Eigen::Vector3d& p, PhantomSurface s) const {
  int best = 0;
  for (int j = 1; j < N(); ++j)
    if (distanceToCircle(p, fundi[index(s)][j]) < distanceToCircle(p, fundi[index(s)][best])) best = j;
  return best;
}
// Distance from p to the crest circle of gyrus `gyrus` (1..N+1; the caps'
// crests are the poles).
inline double AnatomyPhantom::distanceToCrest(const Eigen::Vector3d& p, int gyrus, PhantomSurface s) const {
  return distanceToCircle(p, crests[index(s)][gyrus - 1]);
}
inline double AnatomyPhantom::distanceToCircle(const Eigen::Vector3d& p, const PhantomCircle& c) const {
  const Eigen::Vector3d q = p - options.centre;
  return std::hypot(std::hypot(q.x(), q.y()) - c.rho, p.z() - c.z);
}
// Per white vertex v (and pial vertex v when not fused: it is the column end of white
// vertex v): the analytic gyrus (0 in the medial wall) and slope.
inline std::vector<int> AnatomyPhantom::vertexGyri() const {
  std::vector<int> g(vertexTheta.size());
  for (size_t v = 0; v < g.size(); ++v)
    g[v] = inMedialWall(white.vertices[v]) ? 0 : gyrusOfTheta(vertexTheta[v]);
  return g;
}
inline std::vector<int> AnatomyPhantom::vertexSlopes() const {
  std::vector<int> sl(vertexTheta.size());
  for (size_t v = 0; v < sl.size(); ++v) {
    const double c = crestTheta(gyrusOfTheta(vertexTheta[v]) - 1);
    sl[v] = vertexTheta[v] > c ? 1 : vertexTheta[v] < c ? -1 : 0;
  }
  return sl;
}
// Per pial vertex: the gyrus of its bank (0 in the medial wall).
inline std::vector<int> AnatomyPhantom::pialVertexGyri() const {
  std::vector<int> g(pialVertexTheta.size());
  for (size_t v = 0; v < g.size(); ++v)
    g[v] = inMedialWall(pial.vertices[v]) ? 0 : gyrusOfTheta(pialVertexTheta[v]);
  return g;
}
// The analytic column end (on the pial surface) of a point of the white
// surface: its normal ray's hit with the pial, pialHeight (for white vertex v
// it is pial.vertices[v] when not fused).  Fused, the normal ray near the
// fundus ends on the other bank: the column the Laplace method cannot give.
inline Eigen::Vector3d AnatomyPhantom::columnEnd(const Eigen::Vector3d& whitePoint) const {
  const PhantomFoot f = footOf(whitePoint, -1, 1);
  return pointAt(f.theta, f.phi, pialHeight(f.theta));
}
// The atlas label index of a point (what the atlas holds at a voxel centre).
inline int AnatomyPhantom::atlasLabelAt(const Eigen::Vector3d& p) const {
  if (inMedialWall(p)) return 0;
  const PhantomFoot f = footOf(p);
  if (!f.found) return 0;
  const double s = arc(f.theta);
  int g = 1;
  for (int j = 0; j < N(); ++j)
    if (s > arc(fundusTheta(j)) + options.atlasShift) ++g;
  return 2 * g;
}

namespace phantom_detail {

// The fundus, crest and atlas-border circles of both surfaces.
inline void placeCircles(AnatomyPhantom& ph) {
  const PhantomOptions& options = ph.options;
  const int N = options.fundi;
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
}

inline void measureFoldDepth(AnatomyPhantom& ph) {
  const PhantomOptions& options = ph.options;
  const int N = options.fundi;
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
}

}  // namespace phantom_detail

}  // namespace bf::test
