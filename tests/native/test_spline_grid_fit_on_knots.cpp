// Tests of bf::fitGridSurfaceOnKnots (shared/splines/grid_surface_fit.cpp):
// FITPACK's smoothing spline on caller-given knots.  Checked against
// fitGridSurface on its own knots, against F(p) = S on analytic surfaces, and
// the p = inf case against scipy's LSQBivariateSpline (FITPACK surfit,
// iopt = -1) via tests/peers/scipy_spline_reference.py.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "scipy_peer.h"
#include "splines/grid_surface_fit.h"

namespace {

using bf::test::numbers;
using bf::test::TestNoise;

std::vector<double> uniform(int n, double a, double b) {
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(a + (b - a) * i / (n - 1.0));
  return x;
}

// g equally spaced interior knots in (a, b).
std::vector<double> uniformInterior(int g, double a, double b) {
  std::vector<double> t;
  for (int i = 1; i <= g; ++i) t.push_back(a + (b - a) * i / (g + 1.0));
  return t;
}

std::vector<double> interiorOf(const std::vector<double>& t, int k) {
  return std::vector<double>(t.begin() + k + 1, t.end() - k - 1);
}

struct Grid {
  std::vector<double> u, v, z;
  int dim = 1;
};

// z = sin(u) cos(v) + noise, u in [0, 3], v in [-1, 2].
Grid sineGrid(double noise, unsigned seed) {
  Grid g;
  g.u = uniform(30, 0.0, 3.0);
  g.v = uniform(25, -1.0, 2.0);
  TestNoise rng(seed);
  for (double x : g.u)
    for (double y : g.v) g.z.push_back(std::sin(x) * std::cos(y) + noise * rng.next());
  return g;
}

// A sphere patch of radius 80 (mm, a brain's size), longitude u, colatitude v.
Grid spherePatch(double noise, unsigned seed) {
  Grid g;
  g.dim = 3;
  g.u = uniform(24, 0.0, 1.2);
  g.v = uniform(22, 0.6, 1.8);
  TestNoise rng(seed);
  for (double a : g.u)
    for (double b : g.v) {
      const double r = 80.0 + noise * rng.next();
      g.z.push_back(r * std::cos(a) * std::sin(b));
      g.z.push_back(r * std::sin(a) * std::sin(b));
      g.z.push_back(r * std::cos(b));
    }
  return g;
}

double maxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  double d = 0.0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// (a) fitGridSurface's own knots, fed back, give its surface: the same
// least-squares fit or the same p iteration.
TEST(SplineGridFitOnKnots, ReproducesFitGridSurfaceOnItsKnots) {
  for (const Grid& g : {sineGrid(0.0, 1), sineGrid(0.05, 2), spherePatch(0.3, 3)}) {
    double energy = 0.0;
    for (double z : g.z) energy += z * z;
    for (double f : {0.0, 1e-6, 1e-4, 1e-2, 1.0}) {
      bf::GridSurfaceFitOptions o;
      o.smoothing = f * energy;
      auto ref = bf::fitGridSurface(g.u, g.v, g.z, g.dim, o);
      ASSERT_TRUE(ref) << ref.message();
      auto fit = bf::fitGridSurfaceOnKnots(g.u, g.v, g.z, g.dim, o, interiorOf(ref->knotsU, 3),
                                           interiorOf(ref->knotsV, 3));
      ASSERT_TRUE(fit) << fit.message();
      const double diff = maxAbsDiff(fit->coefficients, ref->coefficients);
      std::printf("dim %d S=%-10.3g knots %zu,%zu  p %-10.4g vs %-10.4g  coef diff %.3g\n", g.dim,
                  o.smoothing, ref->knotsU.size(), ref->knotsV.size(), fit->smoothingP, ref->smoothingP,
                  diff);
      EXPECT_EQ(fit->knotsU, ref->knotsU);
      EXPECT_EQ(fit->knotsV, ref->knotsV);
      EXPECT_LT(diff, 1e-9);
      EXPECT_NEAR(fit->residual, ref->residual, 1e-9 * std::max(1.0, ref->residual));
      if (std::isinf(ref->smoothingP))
        EXPECT_TRUE(std::isinf(fit->smoothingP));
      else
        EXPECT_NEAR(fit->smoothingP, ref->smoothingP, 1e-9 * ref->smoothingP);
    }
  }
}

// (b) On uniform knots: F = S to regrid's tolerance when S lies between
// F(inf) and F(0); the least-squares spline when S < F(inf); the polynomial
// (on the same knots) when S >= F(0).
TEST(SplineGridFitOnKnots, SolvesFofPEqualsSOnUniformKnots) {
  for (const Grid& g : {sineGrid(0.02, 4), spherePatch(0.3, 5)}) {
    const auto tu = uniformInterior(5, g.u.front(), g.u.back());
    const auto tv = uniformInterior(4, g.v.front(), g.v.back());
    bf::GridSurfaceFitOptions o;
    o.smoothing = 0.0;
    auto lsq = bf::fitGridSurfaceOnKnots(g.u, g.v, g.z, g.dim, o, tu, tv);
    ASSERT_TRUE(lsq) << lsq.message();
    EXPECT_TRUE(std::isinf(lsq->smoothingP));
    auto poly = bf::fitGridSurface(g.u, g.v, g.z, g.dim, [] {
      bf::GridSurfaceFitOptions p;
      p.smoothing = 1e300;
      return p;
    }());
    ASSERT_TRUE(poly) << poly.message();
    const double fpInf = lsq->residual, fp0 = poly->residual;
    ASSERT_LT(fpInf, fp0);
    for (double w : {0.01, 0.1, 0.5, 0.9}) {
      o.smoothing = std::exp(std::log(fpInf) + w * (std::log(fp0) - std::log(fpInf)));
      auto fit = bf::fitGridSurfaceOnKnots(g.u, g.v, g.z, g.dim, o, tu, tv);
      ASSERT_TRUE(fit) << fit.message();
      const double rel = std::abs(fit->residual - o.smoothing) / o.smoothing;
      std::printf("dim %d F(inf) %.4g F(0) %.4g S %.4g: F %.6g (|F-S|/S %.2g), p %.4g\n", g.dim, fpInf, fp0,
                  o.smoothing, fit->residual, rel, fit->smoothingP);
      EXPECT_LT(rel, 1e-3);
      EXPECT_GT(fit->smoothingP, 0.0);
      EXPECT_TRUE(std::isfinite(fit->smoothingP));
      EXPECT_EQ(interiorOf(fit->knotsU, 3), tu);
      EXPECT_EQ(interiorOf(fit->knotsV, 3), tv);
      // F really is the spline's residual on the grid.
      double f = 0.0;
      for (size_t i = 0; i < g.u.size(); ++i)
        for (size_t j = 0; j < g.v.size(); ++j) {
          const Eigen::VectorXd s = bf::evaluateSurface(*fit, g.u[i], g.v[j]);
          for (int d = 0; d < g.dim; ++d) {
            const double r = g.z[(i * g.v.size() + j) * g.dim + d] - s[d];
            f += r * r;
          }
        }
      EXPECT_NEAR(f, fit->residual, 1e-8 * fit->residual);
    }
    // S below F(inf): the least-squares spline, the closest these knots come.
    o.smoothing = 0.5 * fpInf;
    auto below = bf::fitGridSurfaceOnKnots(g.u, g.v, g.z, g.dim, o, tu, tv);
    ASSERT_TRUE(below) << below.message();
    EXPECT_TRUE(std::isinf(below->smoothingP));
    EXPECT_EQ(below->coefficients, lsq->coefficients);
    EXPECT_EQ(below->residual, fpInf);
    // S above F(0): the polynomial, written on the given knots.
    o.smoothing = 2.0 * fp0;
    auto above = bf::fitGridSurfaceOnKnots(g.u, g.v, g.z, g.dim, o, tu, tv);
    ASSERT_TRUE(above) << above.message();
    EXPECT_EQ(above->smoothingP, 0.0);
    EXPECT_EQ(above->residual, fp0);
    EXPECT_EQ(interiorOf(above->knotsU, 3), tu);
    double diff = 0.0;
    for (double x : uniform(13, g.u.front(), g.u.back()))
      for (double y : uniform(11, g.v.front(), g.v.back()))
        diff = std::max(diff, (bf::evaluateSurface(*above, x, y) - bf::evaluateSurface(*poly, x, y)).norm());
    EXPECT_LT(diff, 1e-9 * 80.0);
  }
}

// (c) The p = inf case against scipy's LSQBivariateSpline on the grid's
// points: the least-squares problem has one solution, whatever the solver.
TEST(SplineGridFitOnKnots, LeastSquaresMatchesScipyLSQBivariateSpline) {
  struct Case {
    Grid g;
    std::vector<double> tu, tv;
  };
  std::vector<Case> cases;
  cases.push_back({sineGrid(0.0, 6), uniformInterior(5, 0.0, 3.0), uniformInterior(4, -1.0, 2.0)});
  cases.push_back({sineGrid(0.1, 7), {0.3, 0.35, 1.0, 2.5}, {-0.5, 0.0, 1.7}});
  cases.push_back({sineGrid(0.01, 8), uniformInterior(20, 0.0, 3.0), uniformInterior(15, -1.0, 2.0)});
  bf::Json req = bf::Json::array();
  for (const Case& c : cases) {
    bf::Json j = bf::Json::object();
    j.set("kind", "lsqgrid")
        .set("u", bf::Json::numbers(c.g.u.begin(), c.g.u.end()))
        .set("v", bf::Json::numbers(c.g.v.begin(), c.g.v.end()))
        .set("tu", bf::Json::numbers(c.tu.begin(), c.tu.end()))
        .set("tv", bf::Json::numbers(c.tv.begin(), c.tv.end()));
    bf::Json z = bf::Json::array();
    for (size_t i = 0; i < c.g.u.size(); ++i)
      z.push(bf::Json::numbers(c.g.z.begin() + i * c.g.v.size(), c.g.z.begin() + (i + 1) * c.g.v.size()));
    j.set("z", z);
    req.push(j);
  }
  if (std::system("/usr/bin/python3 -c 'import scipy' 2>/dev/null") != 0) GTEST_SKIP() << "no scipy";
  std::string error;
  bf::Json answers = bf::test::runScipyReference(req, "grid_on_knots", &error);
  ASSERT_TRUE(answers.isArray()) << error;
  for (size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    bf::GridSurfaceFitOptions o;  // S = 0 < F(inf): the least-squares spline
    auto fit = bf::fitGridSurfaceOnKnots(c.g.u, c.g.v, c.g.z, 1, o, c.tu, c.tv);
    ASSERT_TRUE(fit) << fit.message();
    const bf::Json& a = answers[i];
    const double knotDiff = std::max(maxAbsDiff(numbers(*a.find("knots_u")), fit->knotsU),
                                     maxAbsDiff(numbers(*a.find("knots_v")), fit->knotsV));
    const double coefDiff = maxAbsDiff(numbers(*a.find("coefficients")), fit->coefficients);
    const double fpRef = a.find("residual")->asNumber();
    std::printf("case %zu: knots %zu,%zu  knot diff %.3g  coef diff %.3g  F %.10g vs scipy %.10g\n", i,
                fit->knotsU.size(), fit->knotsV.size(), knotDiff, coefDiff, fit->residual, fpRef);
    EXPECT_LT(knotDiff, 1e-14);
    EXPECT_LT(coefDiff, 1e-8);
    EXPECT_NEAR(fit->residual, fpRef, 1e-8 * std::max(fpRef, 1e-6));
  }
}

// (d) Knots the data cannot carry are refused with the reason.
TEST(SplineGridFitOnKnots, RejectsBadKnots) {
  const Grid g = sineGrid(0.0, 9);  // u: 30 lines on [0, 3], v: 25 lines on [-1, 2]
  bf::GridSurfaceFitOptions o;
  auto message = [&](std::vector<double> tu, std::vector<double> tv) {
    auto r = bf::fitGridSurfaceOnKnots(g.u, g.v, g.z, 1, o, tu, tv);
    EXPECT_FALSE(r);
    return r ? std::string() : r.message();
  };
  auto has = [](const std::string& m, const char* part) { return m.find(part) != std::string::npos; };
  EXPECT_TRUE(has(message({0.0, 1.0}, {}), "interior knots in u: knot 0 (0.000000) is not strictly inside"));
  EXPECT_TRUE(has(message({}, {0.5, 2.0}), "interior knots in v: knot 1 (2.000000) is not strictly inside"));
  EXPECT_TRUE(has(message({1.0, 1.0}, {}), "knot 1 (1.000000) does not increase strictly"));
  EXPECT_TRUE(has(message({2.0, 1.0}, {}), "does not increase strictly"));
  EXPECT_TRUE(has(message({std::nan("")}, {}), "knot 0 is not finite"));
  EXPECT_TRUE(has(message(uniformInterior(27, 0.0, 3.0), {}),
                  "27 knots, but 30 grid lines of degree 3 support at most 26"));
  // Few enough knots, but four of them between two grid lines (0.1, 0.2).
  EXPECT_TRUE(has(message({0.11, 0.12, 0.13, 0.14, 0.15}, {}), "Schoenberg-Whitney fails"));
  o.periodicU = true;
  EXPECT_TRUE(has(message({1.0}, {}), "periodic directions are not supported"));
  // The interpolation knots are the most the grid supports: accepted.
  o.periodicU = false;
  std::vector<double> most(g.u.begin() + 2, g.u.end() - 2);
  auto r = bf::fitGridSurfaceOnKnots(g.u, g.v, g.z, 1, o, most, {});
  EXPECT_TRUE(r) << r.message();
}

}  // namespace
