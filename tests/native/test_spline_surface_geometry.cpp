// Analytic tests of spline differential geometry, point inversion and
// Hermite blending (shared/splines/spline_surface_geometry.cpp,
// point_inversion.cpp, hermite_blend.cpp) on fitted cylinder and sphere
// patches (thesis Chapters III-B, IV-C, IV-E).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "scipy_peer.h"
#include "splines/grid_surface_fit.h"
#include "splines/hermite_blend.h"
#include "splines/point_inversion.h"
#include "splines/spline_surface_geometry.h"

namespace {

// Fit a d = 3 patch to P(u, v) sampled on an n x n grid over [a0,a1] x [b0,b1] at S' = 0.01.
bf::BSplineSurface fitPatch(const std::function<Eigen::Vector3d(double, double)>& P, double a0, double a1, double b0,
                            double b1, int n = 41, double relative = 0.01) {
  std::vector<double> u, v, xyz;
  for (int i = 0; i < n; ++i) u.push_back(a0 + (a1 - a0) * i / (n - 1));
  for (int j = 0; j < n; ++j) v.push_back(b0 + (b1 - b0) * j / (n - 1));
  for (double x : u)
    for (double y : v) {
      const Eigen::Vector3d p = P(x, y);
      xyz.insert(xyz.end(), {p[0], p[1], p[2]});
    }
  bf::GridSurfaceFitOptions o;
  o.smoothing = relative;
  o.relativeSmoothing = true;
  auto fit = bf::fitGridSurface(u, v, xyz, 3, o);
  EXPECT_TRUE(fit) << fit.message();
  return *fit;
}

// S = S' A_R is spread over the grid points: the denser the grid, the closer
// the fit at a given S' (rms deviation ~ sqrt(S' A_R / N)).
// Patches span kSpan radians: a fit at S' = 0.01 has few knots, so the patch
// must be small enough for few cubic pieces to follow it (as the thesis's
// patches are small pieces of the cortex).
const int kGrid = 41;
const double kSpan = M_PI / 9;

// Worst relative curvature errors over the inner 80 % of the patch.
void checkCurvatures(const bf::BSplineSurface& s, double k1True, double k2True, double scale, const char* name) {
  double e1 = 0, e2 = 0, eSI = 0;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j) {
      const double u = s.uBegin() + (s.uEnd() - s.uBegin()) * (0.1 + 0.8 * i / 20.0);
      const double v = s.vBegin() + (s.vEnd() - s.vBegin()) * (0.1 + 0.8 * j / 20.0);
      auto g = bf::surfaceGeometry(s, u, v);
      ASSERT_TRUE(g) << g.message();
      // Orient outward (away from the axis / centre, which is the origin side).
      double k1 = g->k1, k2 = g->k2;
      if (g->normal.dot(g->point - Eigen::Vector3d(0, 0, g->point.z() * (k2True == 0.0))) < 0) {
        std::swap(k1, k2);
        k1 = -k1;
        k2 = -k2;
      }
      e1 = std::max(e1, std::abs(k1 - k1True) / scale);
      e2 = std::max(e2, std::abs(k2 - k2True) / scale);
      eSI = std::max(eSI, std::abs(bf::shapeIndex(k1, k2) - bf::shapeIndex(k1True, k2True)));
    }
  std::printf("%s: max |k1 - true| / k = %.3g, max |k2 - true| / k = %.3g, shape index error %.3g\n", name, e1, e2,
              eSI);
  EXPECT_LT(e1, 0.01) << name;
  EXPECT_LT(e2, 0.01) << name;
}

TEST(SplineSurfaceGeometry, CylinderPatchCurvatureAtRelativeSmoothing001) {
  const double r = 10.0;
  auto s = fitPatch([&](double a, double z) { return Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z); }, 0.0,
                    kSpan, 0.0, r * kSpan, kGrid);
  checkCurvatures(s, 1.0 / r, 0.0, 1.0 / r, "cylinder r=10");
}

TEST(SplineSurfaceGeometry, SpherePatchCurvatureAtRelativeSmoothing001) {
  const double r = 10.0;
  auto s = fitPatch(
      [&](double a, double b) {
        return Eigen::Vector3d(r * std::cos(a) * std::sin(b), r * std::sin(a) * std::sin(b), r * std::cos(b));
      },
      0.0, kSpan, M_PI / 2 - kSpan / 2, M_PI / 2 + kSpan / 2, kGrid);
  checkCurvatures(s, 1.0 / r, 1.0 / r, 1.0 / r, "sphere r=10");
  // Outward normal on a sphere: a protrusion, shape index +1.
  auto g = bf::surfaceGeometry(s, 0.5 * (s.uBegin() + s.uEnd()), 0.5 * (s.vBegin() + s.vEnd()));
  ASSERT_TRUE(g);
  const bool outward = g->normal.dot(g->point) > 0;
  auto h = bf::surfaceGeometry(s, 0.5 * (s.uBegin() + s.uEnd()), 0.5 * (s.vBegin() + s.vEnd()), !outward);
  EXPECT_NEAR(h->shapeIndex, 1.0, 0.02);
  EXPECT_GT(h->mean, 0.0);
  EXPECT_NEAR(h->curvedness, 0.1, 0.001);
}

TEST(SplineSurfaceGeometry, PointInversionRecoversParameters) {
  const double r = 10.0;
  auto s = fitPatch(
      [&](double a, double z) { return Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z + 0.3 * std::sin(a * 3)); },
      0.0, M_PI / 2, 0.0, 15.0);
  bf::test::TestNoise rng(42);
  double worst = 0;
  for (int i = 0; i < 200; ++i) {
    const double u = s.uBegin() + (s.uEnd() - s.uBegin()) * (0.5 + 0.49 * rng.next());
    const double v = s.vBegin() + (s.vEnd() - s.vBegin()) * (0.5 + 0.49 * rng.next());
    auto g = bf::surfaceGeometry(s, u, v);
    ASSERT_TRUE(g);
    // A point off the surface along the normal (well inside the radius of curvature).
    const Eigen::Vector3d p = g->point + 0.5 * rng.next() * g->normal;
    auto inv = bf::invertPoint(s, p);
    ASSERT_TRUE(inv) << inv.message();
    worst = std::max({worst, std::abs(inv->u - u), std::abs(inv->v - v)});
  }
  std::printf("point inversion: max parameter error %.3g over 200 random points\n", worst);
  EXPECT_LT(worst, 1e-9);
}

TEST(SplineSurfaceGeometry, HermiteBlendSeamIsTangentContinuous) {
  // Two cylinder patches with a gap between a = 1.0 and a = 1.3; the blend
  // runs from patch 1's edge u = u_max to patch 2's edge u = u_min.
  const double r = 10.0;
  auto P = [&](double a, double z) { return Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z + 0.2 * z * a); };
  auto s1 = fitPatch(P, 0.0, 1.0, 0.0, 10.0, 31);
  auto s2 = fitPatch(P, 1.3, 2.3, 0.0, 10.0, 31);
  bf::BlendRail a, b;
  a.surface = &s1;
  a.start = {s1.uEnd(), s1.vBegin()};
  a.end = {s1.uEnd(), s1.vEnd()};
  a.scale = 0.3;  // the gap width in u: tangents of the right magnitude
  b.surface = &s2;
  b.start = {s2.uBegin(), s2.vBegin()};
  b.end = {s2.uBegin(), s2.vEnd()};
  b.scale = 0.3;
  const double angle1 = bf::blendSeamAngleDegrees(a, b, false), angle2 = bf::blendSeamAngleDegrees(a, b, true);
  std::printf("blend seam angles: %.3g deg (patch 1), %.3g deg (patch 2)\n", angle1, angle2);
  EXPECT_LE(angle1, 0.1);
  EXPECT_LE(angle2, 0.1);
  // The blend interpolates the rails.
  for (double t : {0.0, 0.37, 1.0}) {
    EXPECT_LT((bf::evaluateHermiteBlend(a, b, 0.0, t).b - bf::evaluateSurface(s1, s1.uEnd(), t * 10.0)).norm(), 1e-9);
    EXPECT_LT((bf::evaluateHermiteBlend(a, b, 1.0, t).b - bf::evaluateSurface(s2, s2.uBegin(), t * 10.0)).norm(), 1e-9);
  }
}

}  // namespace
