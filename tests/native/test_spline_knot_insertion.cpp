// Tests of Boehm knot insertion (shared/splines/bspline_basis.cpp insertKnot,
// bspline_surface.cpp insertSurfaceKnot): inserting knots leaves the curve or
// surface unchanged (values and derivatives at many parameters), and an
// inserted knot gets the expected multiplicity.  Boehm, CAD 12 (1980).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scipy_peer.h"
#include "splines/bspline_basis.h"
#include "splines/bspline_curve.h"
#include "splines/bspline_surface.h"
#include "splines/grid_surface_fit.h"

namespace {

using bf::test::TestNoise;

int multiplicity(const std::vector<double>& t, double x) {
  return static_cast<int>(std::count(t.begin(), t.end(), x));
}

// A cubic (and a quintic) space curve with a few uneven knots and noisy coefficients.
bf::BSplineCurve testCurve(int k, unsigned seed) {
  TestNoise rng(seed);
  bf::BSplineCurve c;
  c.degree = k;
  c.dim = 3;
  const std::vector<double> interior = {0.15, 0.2, 0.5, 0.5, 0.71, 0.9};
  for (int i = 0; i <= k; ++i) c.knots.push_back(0.0);
  c.knots.insert(c.knots.end(), interior.begin(), interior.end());
  for (int i = 0; i <= k; ++i) c.knots.push_back(1.0);
  const size_t ncoef = c.knots.size() - k - 1;
  for (size_t i = 0; i < ncoef * 3; ++i) c.coefficients.push_back(3.0 * rng.next());
  return c;
}

// Worst difference over 1001 parameters of the derivative of order d,
// relative to its largest magnitude.
double curveDifference(const bf::BSplineCurve& a, const bf::BSplineCurve& b, int d) {
  double diff = 0.0, scale = 0.0;
  for (int i = 0; i <= 1000; ++i) {
    const double t = a.domainBegin() + (a.domainEnd() - a.domainBegin()) * i / 1000.0;
    const Eigen::VectorXd va = bf::evaluateCurve(a, t, d), vb = bf::evaluateCurve(b, t, d);
    diff = std::max(diff, (va - vb).norm());
    scale = std::max(scale, va.norm());
  }
  return diff / scale;
}

TEST(SplineKnotInsertion, CurveUnchangedAndMultiplicityGrows) {
  for (int k : {3, 5}) {
    const bf::BSplineCurve original = testCurve(k, 7 + k);
    bf::BSplineCurve c = original;
    // New knots, an existing simple knot, an existing double knot, a new
    // knot three times, and one close to the end.
    const std::vector<double> inserts = {0.05, 0.33, 0.2, 0.5, 0.62, 0.62, 0.62, 0.999};
    for (double x : inserts) {
      const int before = multiplicity(c.knots, x);
      const size_t n = c.knots.size(), coefficients = c.coefficients.size();
      bf::insertKnot(c.knots, c.coefficients, k, c.dim, x);
      EXPECT_EQ(c.knots.size(), n + 1);
      EXPECT_EQ(c.coefficients.size(), coefficients + c.dim);
      EXPECT_EQ(multiplicity(c.knots, x), before + 1) << "knot " << x;
      EXPECT_TRUE(std::is_sorted(c.knots.begin(), c.knots.end()));
    }
    EXPECT_EQ(multiplicity(c.knots, 0.62), 3);
    EXPECT_EQ(multiplicity(c.knots, 0.5), 3);
    // Values to 1e-12; the derivatives' own evaluation on the short
    // intervals an insertion creates (0.999..1) costs a few digits.
    const double value = curveDifference(original, c, 0);
    const double first = curveDifference(original, c, 1), second = curveDifference(original, c, 2);
    std::printf("curve k=%d: %zu -> %zu knots, max relative change of values %.3g, first derivatives %.3g, "
                "second %.3g\n", k, original.knots.size(), c.knots.size(), value, first, second);
    EXPECT_LT(value, 1e-12);
    EXPECT_LT(first, 1e-10);
    EXPECT_LT(second, 1e-10);
  }
}

// Inserting a knot k times makes the knot's coefficient a point of the curve
// (the curve passes through it): the classical check of Boehm's rule.
TEST(SplineKnotInsertion, FullMultiplicityInterpolatesCoefficient) {
  const int k = 3;
  bf::BSplineCurve c = testCurve(k, 3);
  const double x = 0.4;
  for (int i = 0; i < k; ++i) bf::insertKnot(c.knots, c.coefficients, k, c.dim, x);
  EXPECT_EQ(multiplicity(c.knots, x), k);
  // With x = t[f] = ... = t[f+k-1], only N_{f-1} is nonzero at x (it equals 1):
  // the curve passes through coefficient f - 1.
  const int first = static_cast<int>(std::find(c.knots.begin(), c.knots.end(), x) - c.knots.begin());
  const Eigen::VectorXd value = bf::evaluateCurve(c, x);
  const Eigen::Map<const Eigen::Vector3d> coefficient(&c.coefficients[static_cast<size_t>(first - 1) * 3]);
  EXPECT_LT((value - coefficient).norm(), 1e-12 * std::max(1.0, value.norm()));
}

// Surface: a fitted d = 3 surface, knots inserted in u and in v (new, existing
// and repeated), unchanged in value and first and second partials (each
// relative to its largest magnitude).
TEST(SplineKnotInsertion, SurfaceUnchangedInBothDirections) {
  std::vector<double> u, v, xyz;
  for (int i = 0; i < 25; ++i) u.push_back(i / 24.0);
  for (int j = 0; j < 21; ++j) v.push_back(-1.0 + 2.0 * j / 20.0);
  for (double a : u)
    for (double b : v) xyz.insert(xyz.end(), {a + 0.1 * b * b, b, std::sin(3 * a) * std::cos(2 * b)});
  bf::GridSurfaceFitOptions o;
  o.smoothing = 1e-3;
  auto fit = bf::fitGridSurface(u, v, xyz, 3, o);
  ASSERT_TRUE(fit) << fit.message();
  const bf::BSplineSurface original = *fit;
  bf::BSplineSurface s = original;
  const double existingU = s.knotsU[s.degreeU + 1], existingV = s.knotsV[s.degreeV + 1];
  const int muBefore = multiplicity(s.knotsU, existingU), mvBefore = multiplicity(s.knotsV, existingV);
  for (double x : {0.13, 0.5, 0.5, existingU, 0.77}) bf::insertSurfaceKnot(s, 0, x);
  for (double x : {-0.61, 0.05, existingV, existingV, 0.88}) bf::insertSurfaceKnot(s, 1, x);
  EXPECT_EQ(s.knotsU.size(), original.knotsU.size() + 5);
  EXPECT_EQ(s.knotsV.size(), original.knotsV.size() + 5);
  EXPECT_EQ(s.coefficients.size(), static_cast<size_t>(s.coefficientsU()) * s.coefficientsV() * s.dim);
  EXPECT_EQ(multiplicity(s.knotsU, 0.5), multiplicity(original.knotsU, 0.5) + 2);
  EXPECT_EQ(multiplicity(s.knotsU, existingU), muBefore + 1);
  EXPECT_EQ(multiplicity(s.knotsV, existingV), mvBefore + 2);
  double worst = 0.0;
  for (int du = 0; du <= 2; ++du)
    for (int dv = 0; du + dv <= 2; ++dv) {
      double diff = 0.0, scale = 0.0;
      for (int i = 0; i <= 60; ++i)
        for (int j = 0; j <= 60; ++j) {
          const double a = i / 60.0, b = -1.0 + 2.0 * j / 60.0;
          const Eigen::VectorXd p = bf::evaluateSurface(original, a, b, du, dv);
          diff = std::max(diff, (p - bf::evaluateSurface(s, a, b, du, dv)).norm());
          scale = std::max(scale, p.norm());
        }
      worst = std::max(worst, diff / scale);
    }
  std::printf("surface: %zu x %zu -> %zu x %zu knots, max relative change of value and partials %.3g\n",
              original.knotsU.size(), original.knotsV.size(), s.knotsU.size(), s.knotsV.size(), worst);
  EXPECT_LT(worst, 1e-12);
}

// A periodic surface keeps its shape on the domain after insertion (stored as open there).
TEST(SplineKnotInsertion, PeriodicSurfaceUnchangedOnDomain) {
  std::vector<double> u, v, xyz;
  for (int i = 0; i < 25; ++i) u.push_back(2 * M_PI * i / 24);
  for (int j = 0; j < 9; ++j) v.push_back(j / 8.0);
  for (int i = 0; i < 25; ++i)
    for (double b : v) {
      const double a = i == 24 ? 0.0 : u[i];
      xyz.insert(xyz.end(), {(2 + 0.3 * std::cos(3 * a)) * std::cos(a), (2 + 0.3 * std::cos(3 * a)) * std::sin(a), b});
    }
  bf::GridSurfaceFitOptions o;
  o.periodicU = true;
  o.smoothing = 1e-4;
  auto fit = bf::fitGridSurface(u, v, xyz, 3, o);
  ASSERT_TRUE(fit) << fit.message();
  bf::BSplineSurface s = *fit;
  for (double x : {0.1, 3.0, 2 * M_PI - 0.05}) bf::insertSurfaceKnot(s, 0, x);
  EXPECT_FALSE(s.periodicU);
  double worst = 0.0;
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 10; ++j) {
      const double a = 2 * M_PI * i / 200.0 * (1 - 1e-15), b = j / 10.0;
      for (int du = 0; du <= 2; ++du) {
        const Eigen::VectorXd p = bf::evaluateSurface(*fit, a, b, du, 0);
        worst = std::max(worst, (p - bf::evaluateSurface(s, a, b, du, 0)).norm() / std::max(1.0, p.norm()));
      }
    }
  std::printf("periodic surface: max relative change after insertion %.3g\n", worst);
  EXPECT_LT(worst, 1e-12);
}

}  // namespace
