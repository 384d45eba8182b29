// The fused variant of the folded anatomy phantom (tests/support/anatomy_phantom_fused.h): fundus j's sulcus
// is fused, the pial is each bank's offset white + t(theta) n trimmed at the midline cone theta = theta_j.
// Checked by independent means: the pial mesh by the surface guarantees and
// the self-intersection test, its points against the trimmed profile
// rebuilt here from the closed form (the offset sampled densely, each bank's
// samples kept on its own side of the cone), the analytic surface against
// the mesh by closest points; the truth heights against rays (bisection on
// the cone, ray casts on the pial mesh).  Then the failure the sulcal-
// midline pial algorithm must fix: the Laplace columns on (white, fused
// pial) fold at fundus j, and not on the non-fused phantom.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "../support/anatomy_phantom.h"
#include "anatomy/cortical_columns.h"
#include "cli_runner.h"
#include "core/json.h"
#include "io/file_io.h"
#include "io/mesh_reader.h"
#include "reconstruct/self_intersection.h"
#include "surfaces/surface_guarantees.h"
#include "surfaces/triangle_bvh.h"

namespace bf::test {
namespace {

constexpr int kFused = 2;  // the equator's fundus (theta_j = 90 deg at N = 5)

const AnatomyPhantom& fusedPhantom() {
  static const AnatomyPhantom ph = [] {
    PhantomOptions o;
    o.fusedFundus = kFused;
    const auto start = std::chrono::steady_clock::now();
    AnatomyPhantom p = makeAnatomyPhantom(o);
    std::printf("[fused] built in %.2f s: white %zu vertices, pial %zu vertices %zu triangles\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                p.white.vertices.size(), p.pial.vertices.size(), p.pial.triangles.size());
    return p;
  }();
  return ph;
}
const AnatomyPhantom& plainPhantom() {
  static const AnatomyPhantom ph = makeAnatomyPhantom();
  return ph;
}

// --- the closed form, written again here from the options alone ---
struct Profile {
  double R, A, t, T, w, tj;
  int N;
  explicit Profile(const PhantomOptions& o)
      : R(o.radius),
        A(o.amplitude),
        t(o.thickness),
        T(o.fusedThickness),
        w(o.fusedHalfWidthDeg * M_PI / 180),
        tj((2 * o.fusedFundus + 1) * M_PI / (2 * o.fundi)),
        N(o.fundi) {}
  Eigen::Vector2d white(double th) const {
    const double r = R + A * std::cos(2 * N * th);
    return r * Eigen::Vector2d(std::sin(th), std::cos(th));
  }
  Eigen::Vector2d normal(
      double th) const {  // outward: the tangent (theta increasing) turned counter-clockwise
    const double h = 1e-6;
    const Eigen::Vector2d d = (white(th + h) - white(th - h)).normalized();
    return Eigen::Vector2d(-d.y(), d.x());
  }
  double thickness(double th) const {
    const double x = std::min(1.0, std::abs(th - tj) / w);
    const double s = x * x * x * (x * (6 * x - 15) + 10);  // smootherstep
    return T + (t - T) * s;
  }
  Eigen::Vector2d offset(double th) const { return white(th) + thickness(th) * normal(th); }
};
double polar(const Eigen::Vector2d& m) { return std::atan2(m.x(), m.y()); }
Eigen::Vector2d meridian(const AnatomyPhantom& ph, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = p - ph.options.centre;
  return {std::hypot(q.x(), q.y()), q.z()};
}

// The trimmed profile as a dense polyline sorted by polar angle: offset
// samples of the upper bank (theta < theta_j) left of the cone and of the
// lower bank right of it (the rest is the swallowtail, cut away).
struct Trimmed {
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> psi;
  Eigen::Vector2d crease;  // where the upper bank's kept samples end
  explicit Trimmed(const Profile& pr) {
    const int n = 200000;
    std::vector<std::pair<double, Eigen::Vector2d>> keep;
    double lastUpper = -1;
    for (int i = 0; i <= n; ++i) {
      const double th = M_PI * i / n;
      const Eigen::Vector2d q = pr.offset(th);
      const double a = polar(q);
      if ((th < pr.tj && a < pr.tj) || (th > pr.tj && a > pr.tj)) keep.push_back({a, q});
      if (th < pr.tj && a < pr.tj && a > lastUpper) {
        lastUpper = a;
        crease = q;
      }
    }
    std::sort(keep.begin(), keep.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& [a, q] : keep) {
      psi.push_back(a);
      pts.push_back(q);
    }
  }
  // (Searched within 0.004 rad of polar angle, 0.17 mm at the crease: a point farther from the profile than
  // that only gets a larger distance, so the bounds below stay strict.)
  double distance(const Eigen::Vector2d& m) const {
    const double a = polar(m);
    size_t lo = std::lower_bound(psi.begin(), psi.end(), a - 0.004) - psi.begin();
    const size_t hi =
        std::min(pts.size() - 1, size_t(std::lower_bound(psi.begin(), psi.end(), a + 0.004) - psi.begin()));
    double best = 1e300;
    for (size_t i = lo; i < hi; ++i) {
      const Eigen::Vector2d d = pts[i + 1] - pts[i];
      const double s = std::clamp((m - pts[i]).dot(d) / std::max(1e-30, d.squaredNorm()), 0.0, 1.0);
      best = std::min(best, (m - pts[i] - s * d).norm());
    }
    return best;
  }
};

TEST(AnatomyPhantomFused, PialIsClosedManifoldOutwardAndEmbedded) {
  const AnatomyPhantom& ph = fusedPhantom();
  ASSERT_TRUE(ph.status) << ph.status.message();
  ASSERT_TRUE(validateTriangleMesh(ph.pial));
  ASSERT_EQ(ph.pialVertexTheta.size(), ph.pial.vertices.size());
  // The white is the non-fused phantom's, vertex for vertex.
  EXPECT_EQ(ph.white.triangles, plainPhantom().white.triangles);
  EXPECT_TRUE(ph.white.vertices == plainPhantom().white.vertices);
  const SurfaceGuarantees g = checkClosedSurface(ph.pial);
  EXPECT_TRUE(g.closed && g.manifold && g.oriented && g.outward) << g.toJson().dump();
  EXPECT_EQ(g.components, 1);
  EXPECT_EQ(g.genus, 0);
  double lo = 1e300, hi = 0, sum = 0;
  int count = 0;
  for (const auto& t : ph.pial.triangles)
    for (int c = 0; c < 3; ++c) {
      const double e = (ph.pial.vertices[t[c]] - ph.pial.vertices[t[(c + 1) % 3]]).norm();
      lo = std::min(lo, e);
      hi = std::max(hi, e);
      sum += e;
      ++count;
    }
  std::printf("[fused] pial edges %.3f..%.3f mean %.3f mm, area %.0f mm2, volume %.0f mm3\n", lo, hi,
              sum / count, g.area, g.enclosedVolume);
  EXPECT_NEAR(sum / count, ph.options.targetEdge, 0.15 * ph.options.targetEdge);
  EXPECT_GT(lo, 0.25 * ph.options.targetEdge);
  EXPECT_LT(hi, 2.0 * ph.options.targetEdge);
  const Result<SelfIntersection> self = meshSelfIntersects(ph.pial);
  ASSERT_TRUE(self) << self.message();
  EXPECT_EQ(*self, SelfIntersection::none);
  // White and pial together: nested, not crossing.
  TriangleMesh both = ph.white;
  const int nv = static_cast<int>(both.vertices.size());
  both.vertices.insert(both.vertices.end(), ph.pial.vertices.begin(), ph.pial.vertices.end());
  for (const auto& t : ph.pial.triangles) both.triangles.push_back({t[0] + nv, t[1] + nv, t[2] + nv});
  const Result<SelfIntersection> pair = meshSelfIntersects(both);
  ASSERT_TRUE(pair) << pair.message();
  EXPECT_EQ(*pair, SelfIntersection::none);
  const TriangleBvh pialTree(ph.pial);
  int outside = 0;
  for (size_t v = 0; v < ph.white.vertices.size(); v += 5) outside += !pialTree.inside(ph.white.vertices[v]);
  EXPECT_EQ(outside, 0);
}

// Vertices on the trimmed profile, triangle centroids and edge midpoints within 0.05 mm of it (the
// facets' sag), the analytic surface within 0.05 mm of the mesh (closest points of samples at random
// azimuths), the crease where the rebuilt profile's banks meet.
TEST(AnatomyPhantomFused, PialIsTheTrimmedOffset) {
  const AnatomyPhantom& ph = fusedPhantom();
  ASSERT_TRUE(ph.status) << ph.status.message();
  const Profile pr(ph.options);
  const Trimmed trimmed(pr);
  // The swallowtail is there: the untrimmed offset crosses the cone before the fundus.
  EXPECT_GT(ph.options.fusedThickness, ph.fusedFundusRadius);
  EXPECT_LT(ph.fusedCreaseTheta, pr.tj - 0.01);
  EXPECT_NEAR(ph.fusedCrease.rho, trimmed.crease.x(), 2e-3);
  EXPECT_NEAR(ph.fusedCrease.z - ph.options.centre.z(), trimmed.crease.y(), 2e-3);
  EXPECT_NEAR(polar(trimmed.crease), pr.tj, 1e-4);
  const double creaseHeight = trimmed.crease.norm() - (pr.R - pr.A);
  std::printf(
      "[fused] theta_j - theta_c %.3f deg, crease %.3f mm beyond the fundus along the cone, t(theta_c) %.3f, "
      "fundus concave radius %.3f mm\n",
      (pr.tj - ph.fusedCreaseTheta) * 180 / M_PI, creaseHeight, ph.thicknessAt(ph.fusedCreaseTheta),
      ph.fusedFundusRadius);
  // Concave radius by the closed form r^2 / (r'' - r) at r' = 0.
  const double rf = pr.R - pr.A;
  EXPECT_NEAR(ph.fusedFundusRadius, rf * rf / (4 * pr.N * pr.N * pr.A - rf), 1e-12);

  double worstVertex = 0, worstMid = 0, worstCentroid = 0;
  for (const auto& p : ph.pial.vertices)
    worstVertex = std::max(worstVertex, trimmed.distance(meridian(ph, p)));
  for (const auto& t : ph.pial.triangles) {
    const Eigen::Vector3d &a = ph.pial.vertices[t[0]], &b = ph.pial.vertices[t[1]],
                          &c = ph.pial.vertices[t[2]];
    worstCentroid = std::max(worstCentroid, trimmed.distance(meridian(ph, (a + b + c) / 3)));
    for (const auto& m : {(a + b) / 2, (b + c) / 2, (c + a) / 2})
      worstMid = std::max(worstMid, trimmed.distance(meridian(ph, m)));
  }
  // The analytic surface to the mesh.
  const TriangleBvh tree(ph.pial);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> az(-M_PI, M_PI);
  double worstSurface = 0, worstNearCrease = 0;
  for (size_t i = 0; i < trimmed.pts.size(); i += 20) {
    const Eigen::Vector2d m = trimmed.pts[i];
    const double phi = az(rng);
    const Eigen::Vector3d p =
        ph.options.centre + Eigen::Vector3d(m.x() * std::cos(phi), m.x() * std::sin(phi), m.y());
    const double d = tree.closestPoint(p).distance;
    worstSurface = std::max(worstSurface, d);
    if ((m - trimmed.crease).norm() < 1) worstNearCrease = std::max(worstNearCrease, d);
  }
  std::printf(
      "[fused] distance to the trimmed profile: vertices %.2e, edge midpoints %.4f, centroids %.4f mm; "
      "profile to mesh %.4f (within 1 mm of the crease %.4f) mm\n",
      worstVertex, worstMid, worstCentroid, worstSurface, worstNearCrease);
  EXPECT_LT(worstVertex, 2e-4);  // the rebuilt polyline's own sampling (measured 6e-5)
  EXPECT_LT(worstMid, 0.05);
  EXPECT_LT(worstCentroid, 0.05);
  EXPECT_LT(worstSurface, 0.05);
  // Some pial vertex ring lies on the crease.
  double nearestToCrease = 1e300;
  for (const auto& p : ph.pial.vertices)
    nearestToCrease = std::min(nearestToCrease, (meridian(ph, p) - trimmed.crease).norm());
  EXPECT_LT(nearestToCrease, 2e-3);
  // Bank bookkeeping: the pial vertices' bank parameter lies on the kept parts and gives their point.
  double worstBank = 0;
  for (size_t v = 0; v < ph.pial.vertices.size(); ++v) {
    const double th = ph.pialVertexTheta[v];
    EXPECT_FALSE(th > ph.fusedCreaseTheta + 1e-12 && th < 2 * pr.tj - ph.fusedCreaseTheta - 1e-12) << v;
    worstBank = std::max(
        worstBank, (ph.pointAt(th, ph.pialVertexPhi[v], ph.thicknessAt(th)) - ph.pial.vertices[v]).norm());
  }
  EXPECT_LT(worstBank, 1e-9);
}

// midlineHeight against a bisection for the cone along each normal; pialHeight against ray casts on the
// mesh; fusedHeight = min(t, midline - g/2), below the pial, and its points stay on their bank's side.
TEST(AnatomyPhantomFused, TruthHeightsAgreeWithRays) {
  const AnatomyPhantom& ph = fusedPhantom();
  ASSERT_TRUE(ph.status) << ph.status.message();
  const Profile pr(ph.options);
  const double halfBank = M_PI / (2 * pr.N), g = ph.options.fusedGap;
  double worstMid = 0, worstPial = 0, limitedFrom = HUGE_VAL, minLimited = HUGE_VAL;
  int wrongSide = 0, abovePial = 0;
  for (int i = -999; i <= 999; ++i) {
    const double th = pr.tj + halfBank * i / 1000.0;
    const Eigen::Vector2d p = pr.white(th), n = pr.normal(th);
    // Bisection on the polar angle of p + h n crossing theta_j (the ray meets the cone once, if at all).
    double mid = HUGE_VAL;
    if (i != 0) {
      const double side0 = polar(p) - pr.tj;
      double lo = 0, hi = 200;
      if ((polar(p + hi * n) - pr.tj) * side0 < 0) {
        for (int it = 0; it < 200; ++it) {
          const double h = 0.5 * (lo + hi);
          ((polar(p + h * n) - pr.tj) * side0 > 0 ? lo : hi) = h;
        }
        mid = 0.5 * (lo + hi);
      }
      if (std::isfinite(mid))
        worstMid = std::max(worstMid, std::abs(ph.midlineHeight(th) - mid));
      else
        EXPECT_GT(ph.midlineHeight(th), 200) << th;  // beyond the bisection's reach, or never
    } else {
      mid = ph.fusedFundusRadius;  // the normals' limit at the fundus
      EXPECT_EQ(ph.midlineHeight(th), mid);
    }
    const double fused = ph.fusedHeight(th);
    EXPECT_NEAR(fused, std::min(pr.thickness(th), mid - g / 2), 1e-6) << th;
    if (fused < pr.thickness(th) - 1e-12) {  // limited by the midline
      limitedFrom = std::min(limitedFrom, th);
      minLimited = std::min(minLimited, fused);
    }
    abovePial += fused > ph.pialHeight(th) + 1e-9;
    if (i != 0) wrongSide += (polar(p + fused * n) - pr.tj) * (polar(p) - pr.tj) <= 0;
  }
  EXPECT_LT(worstMid, 1e-6);
  EXPECT_EQ(abovePial, 0);
  EXPECT_EQ(wrongSide, 0);
  // The midline limits a band just wider than the trimmed one (at theta_c the cone is t(theta_c) away, more
  // than t(theta_c) - g/2), and is lowest at the fundus: the focal distance - g/2.
  EXPECT_LT(limitedFrom, ph.fusedCreaseTheta);
  EXPECT_GT(limitedFrom, ph.fusedCreaseTheta - 0.2 * M_PI / 180);
  EXPECT_NEAR(minLimited, ph.fusedFundusRadius - g / 2, 1e-9);
  EXPECT_NEAR(ph.fusedHeight(pr.tj), ph.fusedFundusRadius - g / 2, 1e-12);
  EXPECT_EQ(ph.midlineHeight(pr.tj + 1.5 * halfBank), HUGE_VAL);  // off the banks
  EXPECT_EQ(ph.fusedHeight(pr.tj + 1.5 * halfBank), ph.options.thickness);

  // pialHeight against the mesh: rays from the white vertices of the fused banks (all heights) and a sample
  // elsewhere, along the analytic normal.
  const TriangleBvh tree(ph.pial);
  int rays = 0, trimmedRays = 0;
  for (size_t v = 0; v < ph.white.vertices.size(); ++v) {
    const double th = ph.vertexTheta[v];
    if (!ph.inFusedBanks(th) && v % 13) continue;
    const Eigen::Vector3d a = ph.white.vertices[v], n = ph.pointAt(th, ph.vertexPhi[v], 1) - a;
    const SegmentHit hit = tree.firstHit(a, a + 12 * n);
    ASSERT_GE(hit.triangle, 0) << v;
    const double h = 12 * hit.t, expected = ph.pialHeight(th);
    worstPial = std::max(worstPial, std::abs(h - expected));
    ++rays;
    if (th > ph.fusedCreaseTheta && th < 2 * pr.tj - ph.fusedCreaseTheta) {
      ++trimmedRays;
      EXPECT_LT(expected, pr.thickness(th));  // the other bank is hit before the own offset
    }
  }
  std::printf(
      "[fused] midlineHeight vs bisection %.1e mm; pialHeight vs %d ray casts (%d across the trimmed band) "
      "worst %.4f mm; fusedHeight limited by the midline from %.3f deg before the fundus, %.3f mm at it\n",
      worstMid, rays, trimmedRays, worstPial, (pr.tj - limitedFrom) * 180 / M_PI, minLimited);
  EXPECT_GT(trimmedRays, 100);
  EXPECT_LT(worstPial, 0.05);
}

// What the Laplace columns do at the fused fundus.  Expected (the brief): folds, the two banks' columns
// ending on the same pial cap.  Measured: they do NOT fold, here: streamlines of a gradient field cannot
// cross, and this fused sulcus (a 5.2 mm fundus radius, 5.8 mm of grey above it) is resolved by the 0.5 mm
// grid; both phantoms give no folded triangle and no crossing, and the fused banks' columns stay on their
// side of the midline and end in order beside the crease.  What does differ is what the normal rays do:
// across the trimmed band the white normal reaches the other bank's pial (pialHeight), so "push each vertex
// to the pial along its normal" swaps the banks; the Laplace ends there lie off the normal, on the own bank.
struct ColumnRun {
  ColumnCheck check;
  int banks = 0;           // white vertices between the crests around fundus j
  int crossCone = 0;       // of them, off the fundus ring (|theta - theta_j| > 0.2 deg), ending past the cone
  int trimmed = 0;         // white vertices of the trimmed band (normal crosses the cone before the pial)
  int trimmedOwnSide = 0;  // of them, Laplace end on their own side of the cone
  int fallbacks = 0;
  double fundusLength = 0;  // mean Laplace length of white vertices within 0.2 deg of the fundus
};
ColumnRun runColumns(const AnatomyPhantom& ph, double tj, double bandLo, double bandHi) {
  ColumnRun run;
  const auto start = std::chrono::steady_clock::now();
  const Result<CorticalColumns> c = corticalColumns(ph.white, ph.pial);
  EXPECT_TRUE(c) << c.message();
  if (!c) return run;
  run.check = checkColumns(ph.white, ph.pial, *c);
  run.fallbacks = c->fallbacks;
  const double halfBank = M_PI / (2 * ph.N()), ring = 0.2 * M_PI / 180;
  int atFundus = 0;
  for (size_t v = 0; v < ph.white.vertices.size(); ++v) {
    const double th = ph.vertexTheta[v];
    if (std::abs(th - tj) >= halfBank) continue;
    ++run.banks;
    const bool past = (ph.polarAngleOf(c->whiteToPial[v]) - tj) * (th - tj) < 0;
    if (std::abs(th - tj) > ring) run.crossCone += past;
    if (th > bandLo && th < bandHi) {
      ++run.trimmed;
      run.trimmedOwnSide += !past;
    }
    if (std::abs(th - tj) <= ring) {
      run.fundusLength += c->whiteLengthMm[v];
      ++atFundus;
    }
  }
  run.fundusLength /= std::max(1, atFundus);
  std::printf(
      "[fused] columns (%s): %.1f s; folded %d white + %d pial triangles; crossing white %d pial %d; "
      "fallbacks %d; of %d bank vertices %d end past the cone; trimmed band %d, %d ending on their own "
      "side; length at the fundus %.3f mm\n",
      ph.fused() ? "fused" : "not fused",
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
      run.check.foldedTriangles, run.check.foldedPialTriangles, run.check.crossingWhite,
      run.check.crossingPial, run.fallbacks, run.banks, run.crossCone, run.trimmed, run.trimmedOwnSide,
      run.fundusLength);
  return run;
}

TEST(AnatomyPhantomFused, LaplaceColumnsDoNotFoldButLeaveTheNormals) {
  const AnatomyPhantom& fused = fusedPhantom();
  ASSERT_TRUE(fused.status) << fused.status.message();
  const AnatomyPhantom& plain = plainPhantom();
  const double tj = fused.fusedTheta(), lo = fused.fusedCreaseTheta, hi = 2 * tj - lo;
  const ColumnRun f = runColumns(fused, tj, lo, hi);
  const ColumnRun p = runColumns(plain, tj, lo, hi);
  for (const ColumnRun* r : {&f, &p}) {
    EXPECT_EQ(r->check.foldedTriangles, 0);
    EXPECT_EQ(r->check.foldedPialTriangles, 0);
    EXPECT_EQ(r->check.crossingWhite + r->check.crossingPial, 0);
    EXPECT_EQ(r->fallbacks, 0);
    EXPECT_EQ(r->crossCone, 0);
  }
  // Fused: the trimmed band's normals all reach the other bank, its Laplace columns (nearly) all stay on
  // their own; their length at the fundus lies between fusedHeight and the crease.
  ASSERT_GT(f.trimmed, 1000);
  int normalsCross = 0;
  for (size_t v = 0; v < fused.white.vertices.size(); ++v) {
    const double th = fused.vertexTheta[v];
    if (!(th > lo && th < hi) || std::abs(th - tj) < 1e-9) continue;
    const Eigen::Vector3d end = fused.pointAt(th, fused.vertexPhi[v], fused.pialHeight(th));
    normalsCross += (fused.polarAngleOf(end) - tj) * (th - tj) < 0;
  }
  EXPECT_EQ(normalsCross, f.trimmed);
  EXPECT_GE(f.trimmedOwnSide, 0.99 * f.trimmed);
  EXPECT_GT(f.fundusLength, fused.fusedHeight(tj));
  EXPECT_LT(f.fundusLength, fused.pialHeight(tj) + 0.05);
  EXPECT_NEAR(p.fundusLength, plain.options.thickness, 0.05);
}

// The white pushed along its normals, on the white's connectivity: to the fused pial (pialHeight) the
// trimmed band's two banks swap sides of the midline, so the surface crosses itself; to fusedHeight
// (midline - g/2) they stay apart.
TEST(AnatomyPhantomFused, PushingToTheMidlineKeepsTheBanksApart) {
  const AnatomyPhantom& ph = fusedPhantom();
  ASSERT_TRUE(ph.status) << ph.status.message();
  auto pushed = [&](bool toMidline) {
    TriangleMesh m = ph.white;
    for (size_t v = 0; v < m.vertices.size(); ++v) {
      const double th = ph.vertexTheta[v];
      m.vertices[v] = ph.pointAt(th, ph.vertexPhi[v], toMidline ? ph.fusedHeight(th) : ph.pialHeight(th));
    }
    return m;
  };
  const TriangleMesh naive = pushed(false), limited = pushed(true);
  const Result<SelfIntersection> a = meshSelfIntersects(naive), b = meshSelfIntersects(limited);
  ASSERT_TRUE(a && b);
  std::printf("[fused] white pushed to pialHeight: %s; to fusedHeight: %s\n",
              *a == SelfIntersection::found ? "self-intersects" : "embedded",
              *b == SelfIntersection::found ? "self-intersects" : "embedded");
  EXPECT_EQ(*a, SelfIntersection::found);
  EXPECT_EQ(*b, SelfIntersection::none);
}

// The CLI writes the fused variant: its own pial mesh and the truth heights per white vertex.
TEST(AnatomyPhantomFused, CliWritesTheFusedVariant) {
  const AnatomyPhantom& ph = fusedPhantom();
  const auto dir = scratchDir("anatomy_phantom_fused_files");
  const std::string cmd = std::string("'") + BF_ANATOMY_PHANTOM + "' '" + dir.string() + "' --fused-fundus " +
                          std::to_string(kFused);
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const Result<TriangleMesh> pial = io::readMesh((dir / "pial.ply").string());
  ASSERT_TRUE(pial) << pial.message();
  EXPECT_EQ(pial->triangles, ph.pial.triangles);
  const Result<std::string> text = io::readTextFile((dir / "truth.json").string());
  ASSERT_TRUE(text);
  const Result<Json> truth = parseJson(*text);
  ASSERT_TRUE(truth) << truth.message();
  const Json* f = truth->find("fused");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->find("fundus")->asNumber(), kFused);
  EXPECT_NEAR(f->find("crease")->find("rho")->asNumber(), ph.fusedCrease.rho, 1e-9);
  const Json& h = *f->find("white_fused_height");
  ASSERT_EQ(h.size(), ph.white.vertices.size());
  for (size_t v = 0; v < h.size(); v += 97)
    EXPECT_NEAR(h[v].asNumber(), ph.fusedHeight(ph.vertexTheta[v]), 1e-9);
  // Not fused: no "fused" entry; an impossible fusion is refused.
  const std::string bad = std::string("'") + BF_ANATOMY_PHANTOM + "' '" + (dir / "bad").string() +
                          "' --fused-fundus 1 --fused-thickness 4 2> /dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);  // 4 mm < the 5.2 mm concave radius: nothing to fuse
}

TEST(AnatomyPhantomFused, RefusesFusionsThatCannotBe) {
  PhantomOptions o;
  o.fusedFundus = 5;  // N = 5: fundi 0..4
  EXPECT_FALSE(makeAnatomyPhantom(o).status);
  o.fusedFundus = 0;
  o.fusedThickness = 5;  // below the concave radius
  const AnatomyPhantom thin = makeAnatomyPhantom(o);
  ASSERT_FALSE(thin.status);
  EXPECT_NE(thin.status.message().find("concave radius"), std::string::npos);
  o.fusedThickness = 6;
  o.fusedHalfWidthDeg = 40;  // past the neighbouring fundi
  EXPECT_FALSE(makeAnatomyPhantom(o).status);
}

}  // namespace
}  // namespace bf::test
