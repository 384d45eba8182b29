// Tests of bf::fitGridSurface (shared/splines/grid_surface_fit.cpp) against
// FITPACK's regrid (scipy RectBivariateSpline, via
// tests/peers/scipy_spline_reference.py), and of its parametric R^3 form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scipy_peer.h"
#include "splines/grid_surface_fit.h"

namespace {

using bf::Json;
using bf::test::numbers;
using bf::test::TestNoise;

struct GridCase {
  std::string name;
  std::vector<double> u, v, z;  // z u-major
  double s = 0.0;
};

std::vector<double> axis(int n, double a, double b, double warp) {
  std::vector<double> x;
  for (int i = 0; i < n; ++i) {
    const double f = i / (n - 1.0);
    x.push_back(a + (b - a) * (warp == 0.0 ? f : std::pow(f, warp)));
  }
  return x;
}

template <class F>
GridCase makeCase(const std::string& name, std::vector<double> u, std::vector<double> v, F f, double noise,
                  unsigned seed) {
  TestNoise rng(seed);
  GridCase c;
  c.name = name;
  c.u = u;
  c.v = v;
  for (double x : u)
    for (double y : v) c.z.push_back(f(x, y) + noise * rng.next());
  return c;
}

std::vector<GridCase> gridCases() {
  std::vector<GridCase> base;
  base.push_back(makeCase("smooth", axis(30, 0, 3, 0), axis(25, -1, 2, 0),
                          [](double x, double y) { return std::sin(x) * std::cos(y) + 0.1 * x * y; }, 0.0, 1));
  base.push_back(makeCase("noisy", axis(40, 0, 4, 0), axis(35, 0, 3, 0),
                          [](double x, double y) { return std::sin(2 * x) + std::cos(3 * y); }, 0.1, 2));
  base.push_back(makeCase("steep", axis(35, -1, 1, 0), axis(30, -1, 1, 0),
                          [](double x, double y) { return std::tanh(10 * (x + 0.3 * y)); }, 0.01, 3));
  base.push_back(makeCase("nearly flat", axis(20, 0, 1, 0), axis(22, 0, 1, 0),
                          [](double x, double y) { return 1.0 + 1e-3 * x - 2e-3 * y + 1e-4 * x * y * y; }, 1e-5, 4));
  base.push_back(makeCase("non-uniform", axis(28, 0, 5, 1.7), axis(33, -2, 2, 1.4),
                          [](double x, double y) { return std::exp(-0.3 * x) * std::sin(2 * y) + 0.2 * y; }, 0.02, 5));
  std::vector<GridCase> cases;
  for (const GridCase& b : base) {
    // S relative to the size of the data: interpolation .. beyond the least-squares polynomial.
    double energy = 0.0;
    double mean = 0.0;
    for (double z : b.z) mean += z;
    mean /= b.z.size();
    for (double z : b.z) energy += (z - mean) * (z - mean);
    for (double f : {0.0, 1e-4, 1e-2, 1e-1, 10.0}) {
      GridCase c = b;
      c.s = f * energy;
      c.name = b.name + " S=" + std::to_string(c.s);
      cases.push_back(c);
    }
  }
  return cases;
}

TEST(SplineGridFit, MatchesScipyRectBivariateSpline) {
  std::vector<GridCase> cases = gridCases();
  Json req = Json::array();
  for (const auto& c : cases) {
    Json j = Json::object();
    j.set("kind", "regrid").set("u", Json::numbers(c.u.begin(), c.u.end())).set("v", Json::numbers(c.v.begin(), c.v.end()));
    Json z = Json::array();
    for (size_t i = 0; i < c.u.size(); ++i)
      z.push(Json::numbers(c.z.begin() + i * c.v.size(), c.z.begin() + (i + 1) * c.v.size()));
    j.set("z", z).set("s", c.s);
    req.push(j);
  }
  std::string error;
  Json answers = bf::test::runScipyReference(req, "grid_scalar", &error);
  ASSERT_TRUE(answers.isArray()) << error;
  std::printf("%-36s %9s %9s %11s %11s %11s\n", "case", "nu,nv", "ref", "knot diff", "F rel diff", "value diff");
  for (size_t i = 0; i < cases.size(); ++i) {
    const GridCase& c = cases[i];
    bf::GridSurfaceFitOptions o;
    o.smoothing = c.s;
    auto fit = bf::fitGridSurface(c.u, c.v, c.z, 1, o);
    ASSERT_TRUE(fit) << fit.message();
    const Json& a = answers[i];
    auto tu = numbers(*a.find("knots_u")), tv = numbers(*a.find("knots_v"));
    const double fpRef = a.find("residual")->asNumber();
    double knotDiff = (tu.size() == fit->knotsU.size() && tv.size() == fit->knotsV.size()) ? 0.0 : INFINITY;
    for (size_t j = 0; j < std::min(tu.size(), fit->knotsU.size()); ++j)
      knotDiff = std::max(knotDiff, std::abs(tu[j] - fit->knotsU[j]));
    for (size_t j = 0; j < std::min(tv.size(), fit->knotsV.size()); ++j)
      knotDiff = std::max(knotDiff, std::abs(tv[j] - fit->knotsV[j]));
    auto [lo, hi] = std::minmax_element(c.z.begin(), c.z.end());
    const double range = *hi - *lo;
    double valueDiff = 0.0;
    const Json& values = *a.find("values");
    for (size_t iu = 0; iu < c.u.size(); ++iu)
      for (size_t iv = 0; iv < c.v.size(); ++iv)
        valueDiff = std::max(valueDiff, std::abs(bf::evaluateSurface(*fit, c.u[iu], c.v[iv])[0] -
                                                 values[iu][iv].asNumber()));
    const double fpRel = std::abs(fit->residual - fpRef) / std::max(std::abs(fpRef), 1e-300);
    char sizes[32], ref[32];
    std::snprintf(sizes, sizeof sizes, "%zu,%zu", fit->knotsU.size(), fit->knotsV.size());
    std::snprintf(ref, sizeof ref, "%zu,%zu", tu.size(), tv.size());
    std::printf("%-36s %9s %9s %11.3g %11.3g %11.3g\n", c.name.c_str(), sizes, ref, knotDiff,
                c.s > 0 ? fpRel : fit->residual, valueDiff / range);
    EXPECT_LT(knotDiff, 1e-12 * 10) << c.name;
    if (c.s > 0) EXPECT_LT(fpRel, 1e-6) << c.name;
    EXPECT_LT(valueDiff, 1e-8 * range) << c.name;
  }
}

// The parametric form: d = 3 coordinates on common knots, F summed over them.
// Coordinates that the spline reproduces exactly add nothing to F, so a d = 3
// fit of (f, 0, 0) must equal the scalar fit of f (knots, F, coefficients).
TEST(SplineGridFit, ParametricFormReducesToScalar) {
  GridCase c = gridCases()[7];
  std::vector<double> xyz;
  for (double z : c.z) {
    xyz.push_back(z);
    xyz.push_back(0.0);
    xyz.push_back(0.0);
  }
  bf::GridSurfaceFitOptions o;
  o.smoothing = c.s;
  auto scalar = bf::fitGridSurface(c.u, c.v, c.z, 1, o);
  auto vec = bf::fitGridSurface(c.u, c.v, xyz, 3, o);
  ASSERT_TRUE(scalar && vec);
  EXPECT_EQ(scalar->knotsU, vec->knotsU);
  EXPECT_EQ(scalar->knotsV, vec->knotsV);
  EXPECT_NEAR(scalar->residual, vec->residual, 1e-12 * scalar->residual);
  for (size_t i = 0; i < scalar->coefficients.size(); ++i)
    EXPECT_NEAR(scalar->coefficients[i], vec->coefficients[3 * i], 1e-12);
}

TEST(SplineGridFit, RejectsBadInput) {
  bf::GridSurfaceFitOptions o;
  std::vector<double> u = {0, 1, 2, 3, 4}, v = {0, 1, 2, 3};
  std::vector<double> z(20, 1.0);
  EXPECT_TRUE(bf::fitGridSurface(u, v, z, 1, o));
  EXPECT_FALSE(bf::fitGridSurface({0, 1, 1, 3, 4}, v, z, 1, o));
  EXPECT_FALSE(bf::fitGridSurface(u, {0, 1, 2}, std::vector<double>(15, 1.0), 1, o));
  EXPECT_FALSE(bf::fitGridSurface(u, v, std::vector<double>(19, 1.0), 1, o));
  z[7] = NAN;
  auto bad = bf::fitGridSurface(u, v, z, 1, o);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.message().find("(1, 3)"), std::string::npos) << bad.message();
}

}  // namespace
