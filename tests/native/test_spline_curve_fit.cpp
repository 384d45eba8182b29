// Tests of bf::fitCurve / bf::evaluateCurve (shared/splines/curve_fit.cpp):
// agreement with FITPACK (scipy splrep / splprep, run by
// tests/peers/scipy_spline_reference.py) and analytic cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scipy_peer.h"
#include "splines/bspline_curve.h"
#include "splines/curve_fit.h"

namespace {

using bf::Json;
using bf::test::numbers;
using bf::test::TestNoise;

struct CurveCase {
  std::string name;
  std::vector<double> t, values;
  int dim = 1;
  bool periodic = false;
  double s = 0.0;
};

double range(const std::vector<double>& v) {
  auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return *hi - *lo;
}

std::vector<CurveCase> scalarCases() {
  std::vector<CurveCase> cases;
  // Open: noisy sine on non-uniform x; S from interpolation to beyond the polynomial.
  {
    TestNoise noise(1);
    CurveCase c;
    const int m = 120;
    for (int i = 0; i < m; ++i) {
      const double x = 10.0 * std::pow(i / (m - 1.0), 1.3);
      c.t.push_back(x);
      c.values.push_back(std::sin(x) + 0.5 * std::cos(2.7 * x) + 0.05 * noise.next());
    }
    for (double s : {0.0, 0.01, 0.1, 1.0, 10.0, 100.0, 1e4}) {
      c.s = s;
      c.name = "open sine m=120 S=" + std::to_string(s);
      cases.push_back(c);
    }
  }
  // Open: steep step (tanh), uniform x.
  {
    TestNoise noise(2);
    CurveCase c;
    for (int i = 0; i < 200; ++i) {
      const double x = i * 0.05;
      c.t.push_back(x);
      c.values.push_back(std::tanh(8.0 * (x - 5.0)) + 0.01 * noise.next());
    }
    for (double s : {0.005, 0.05, 0.5}) {
      c.s = s;
      c.name = "open tanh m=200 S=" + std::to_string(s);
      cases.push_back(c);
    }
  }
  // Periodic: noisy periodic function, last value = first.
  {
    TestNoise noise(3);
    CurveCase c;
    c.periodic = true;
    const int m = 90;
    for (int i = 0; i < m; ++i) {
      const double x = 2.0 * M_PI * i / (m - 1.0) + 0.02 * std::sin(5.0 * i);
      c.t.push_back(x);
      c.values.push_back(std::sin(x) + 0.3 * std::sin(3 * x) + 0.05 * noise.next());
    }
    c.t.back() = 2.0 * M_PI;
    c.values.back() = c.values.front();
    for (double s : {0.0, 0.02, 0.2, 2.0, 20.0, 1e4}) {
      c.s = s;
      c.name = "periodic m=90 S=" + std::to_string(s);
      cases.push_back(c);
    }
  }
  return cases;
}

// A noisy closed contour parameterised by cumulative chord length, first point
// appended at t = L: the contour stage's call.
CurveCase contourCase(int m, double noiseLevel, double s, unsigned seed) {
  TestNoise noise(seed);
  CurveCase c;
  c.dim = 2;
  c.periodic = true;
  c.s = s;
  std::vector<double> xy;
  for (int i = 0; i < m; ++i) {
    const double a = 2.0 * M_PI * i / m;
    const double r = 10.0 + 2.0 * std::cos(5.0 * a) + noiseLevel * noise.next();
    xy.push_back(r * std::cos(a));
    xy.push_back(r * std::sin(a) * 0.7);
  }
  xy.push_back(xy[0]);
  xy.push_back(xy[1]);
  double L = 0.0;
  c.t.push_back(0.0);
  for (int i = 1; i <= m; ++i) {
    L += std::hypot(xy[2 * i] - xy[2 * i - 2], xy[2 * i + 1] - xy[2 * i - 1]);
    c.t.push_back(L);
  }
  c.values = xy;
  c.name = "closed contour m=" + std::to_string(m) + " S=" + std::to_string(s);
  return c;
}

Json request(const CurveCase& c) {
  Json j = Json::object();
  if (c.dim == 1) {
    j.set("kind", "splrep").set("x", Json::numbers(c.t.begin(), c.t.end()));
    j.set("y", Json::numbers(c.values.begin(), c.values.end()));
  } else {
    j.set("kind", "splprep").set("u", Json::numbers(c.t.begin(), c.t.end()));
    Json pts = Json::array();
    for (size_t i = 0; i < c.t.size(); ++i)
      pts.push(Json::numbers(c.values.begin() + i * c.dim, c.values.begin() + (i + 1) * c.dim));
    j.set("points", pts);
  }
  j.set("s", c.s).set("per", c.periodic ? 1 : 0).set("k", 3);
  return j;
}

void compareWithScipy(const std::vector<CurveCase>& cases, const std::string& name) {
  Json req = Json::array();
  for (const auto& c : cases) req.push(request(c));
  std::string error;
  Json answers = bf::test::runScipyReference(req, name, &error);
  ASSERT_TRUE(answers.isArray()) << error;
  ASSERT_EQ(answers.size(), cases.size());
  std::printf("%-40s %5s %5s %12s %12s %12s\n", "case", "n", "n_ref", "knot diff", "F rel diff", "value diff");
  for (size_t i = 0; i < cases.size(); ++i) {
    const CurveCase& c = cases[i];
    bf::CurveFitOptions o;
    o.periodic = c.periodic;
    o.smoothing = c.s;
    auto fit = bf::fitCurve(c.t, c.values, c.dim, {}, o);
    ASSERT_TRUE(fit) << c.name << ": " << fit.message();
    const Json& a = answers[i];
    std::vector<double> knots = numbers(*a.find("knots"));
    const double fpRef = a.find("residual")->asNumber();
    double knotDiff = knots.size() == fit->knots.size() ? 0.0 : INFINITY;
    for (size_t j = 0; j < knots.size() && j < fit->knots.size(); ++j)
      knotDiff = std::max(knotDiff, std::abs(knots[j] - fit->knots[j]));
    const double fpRel = std::abs(fit->residual - fpRef) / std::max({std::abs(fpRef), c.s, 1e-300});
    const double yRange = range(c.values);
    double valueDiff = 0.0;
    const Json& values = *a.find("values");
    for (size_t j = 0; j < c.t.size(); ++j) {
      Eigen::VectorXd v = bf::evaluateCurve(*fit, c.t[j]);
      for (int d = 0; d < c.dim; ++d) {
        const double ref = c.dim == 1 ? values[j].asNumber() : values[j][d].asNumber();
        valueDiff = std::max(valueDiff, std::abs(v[d] - ref));
      }
    }
    std::printf("%-40s %5zu %5zu %12.3g %12.3g %12.3g\n", c.name.c_str(), fit->knots.size(), knots.size(),
                knotDiff, fpRel, valueDiff / yRange);
    EXPECT_EQ(fit->knots.size(), knots.size()) << c.name;
    EXPECT_LT(knotDiff, 1e-9 * range(c.t)) << c.name;
    // At S = 0 both residuals are rounding noise: compare absolutely.
    if (c.s > 0) EXPECT_LT(fpRel, 1e-6) << c.name << " F=" << fit->residual << " ref=" << fpRef;
    else EXPECT_LT(fit->residual, 1e-18 * yRange * yRange * c.t.size() + 1e-20) << c.name;
    EXPECT_LT(valueDiff, 1e-8 * yRange) << c.name;
  }
}

TEST(SplineCurveFit, ScalarMatchesScipySplrep) { compareWithScipy(scalarCases(), "curve_scalar"); }

TEST(SplineCurveFit, ClosedContoursMatchScipySplprep) {
  std::vector<CurveCase> cases;
  cases.push_back(contourCase(20, 0.1, 0.5, 4));
  cases.push_back(contourCase(200, 0.2, 5.0, 5));
  cases.push_back(contourCase(200, 0.2, 0.0, 6));
  cases.push_back(contourCase(1000, 0.3, 50.0, 7));
  cases.push_back(contourCase(3000, 0.3, 200.0, 8));
  cases.push_back(contourCase(500, 0.05, 1e5, 9));  // collapses to the centroid
  compareWithScipy(cases, "curve_closed");
}

TEST(SplineCurveFit, OpenParametricMatchesScipySplprep) {
  std::vector<CurveCase> cases;
  for (double s : {0.0, 0.5, 5.0}) {
    TestNoise noise(10);
    CurveCase c;
    c.dim = 3;
    c.s = s;
    for (int i = 0; i < 80; ++i) {
      const double u = i / 79.0;
      c.t.push_back(u);
      c.values.push_back(std::cos(6 * u) + 0.05 * noise.next());
      c.values.push_back(std::sin(6 * u) + 0.05 * noise.next());
      c.values.push_back(2 * u + 0.05 * noise.next());
    }
    c.name = "open helix d=3 S=" + std::to_string(s);
    cases.push_back(c);
  }
  compareWithScipy(cases, "curve_open_param");
}

TEST(SplineCurveFit, InterpolationReproducesData) {
  for (bool periodic : {false, true}) {
    std::vector<double> t, y;
    for (int i = 0; i < 30; ++i) {
      t.push_back(i + 0.3 * std::sin(i));
      y.push_back(std::exp(-0.01 * i * i) * std::cos(i));
    }
    if (periodic) y.back() = y.front();
    bf::CurveFitOptions o;
    o.periodic = periodic;
    auto fit = bf::fitCurve(t, y, 1, {}, o);
    ASSERT_TRUE(fit) << fit.message();
    for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(bf::evaluateCurve(*fit, t[i])[0], y[i], 1e-12);
  }
}

// Curvature of a periodic fit to points of a circle: interpolation (S = 0)
// and a light smoothing fit; the cubic spline's curvature error is O(H^2) in
// the knot spacing H.
TEST(SplineCurveFit, PeriodicCircleHasCurvatureOneOverR) {
  const double r = 7.5;
  const int m = 360;
  std::vector<double> t, xy;
  for (int i = 0; i <= m; ++i) {
    const double a = 2 * M_PI * i / m;
    t.push_back(r * a);
    xy.push_back(r * std::cos(a));
    xy.push_back(r * std::sin(a));
  }
  for (double s : {0.0, 1e-8}) {
    bf::CurveFitOptions o;
    o.periodic = true;
    o.smoothing = s;
    auto fit = bf::fitCurve(t, xy, 2, {}, o);
    ASSERT_TRUE(fit) << fit.message();
    double worst = 0.0;
    for (int i = 0; i < 1000; ++i) {
      const double u = t.back() * i / 1000.0;
      Eigen::VectorXd d1 = bf::evaluateCurve(*fit, u, 1), d2 = bf::evaluateCurve(*fit, u, 2);
      const double kappa = std::abs(d1[0] * d2[1] - d1[1] * d2[0]) / std::pow(d1.norm(), 3);
      worst = std::max(worst, std::abs(kappa * r - 1.0));
    }
    std::printf("circle r=%g S=%g: %zu knots, max relative curvature error %.3g\n", r, s, fit->knots.size(), worst);
    EXPECT_LT(worst, s == 0.0 ? 1e-3 : 5e-3);
  }
}

TEST(SplineCurveFit, RejectsBadInput) {
  bf::CurveFitOptions o;
  std::vector<double> t = {0, 1, 2, 3, 4, 5}, y = {0, 1, 0, 1, 0, 1};
  EXPECT_FALSE(bf::fitCurve({0, 1, 1, 3, 4, 5}, y, 1, {}, o));
  EXPECT_FALSE(bf::fitCurve({0, 1, 2}, {0, 1, 2}, 1, {}, o));
  o.smoothing = -1;
  EXPECT_FALSE(bf::fitCurve(t, y, 1, {}, o));
  o.smoothing = 1;
  EXPECT_FALSE(bf::fitCurve(t, {0, 1, NAN, 1, 0, 1}, 1, {}, o));
  EXPECT_FALSE(bf::fitCurve(t, y, 2, {}, o));
  EXPECT_FALSE(bf::fitCurve(t, y, 1, {1, 1}, o));
  auto bad = bf::fitCurve({0, 1, 1, 3, 4, 5}, y, 1, {}, o);
  EXPECT_NE(bad.message().find("t[2]"), std::string::npos) << bad.message();
}

}  // namespace
