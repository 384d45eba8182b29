// Tests of bf::fitGridSurface (shared/splines/grid_surface_fit.cpp) against
// FITPACK's regrid (scipy RectBivariateSpline, via
// tests/peers/scipy_spline_reference.py), and of its parametric R^3 form
// (parsur), open against regrid and periodic (which scipy does not expose)
// against analytic tori and cylinders.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scipy_peer.h"
#include "splines/bspline_basis.h"
#include "splines/derivative_discontinuity.h"
#include "splines/grid_surface_fit.h"
#include "splines/spline_surface_geometry.h"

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

// parsur without periodicity against regrid: x = a u + b and y = c v + d
// are reproduced exactly by every bicubic smoothing spline (no data residual,
// no derivative jumps), so the joint d = 3 fit must make exactly the choices
// of scipy's scalar fit of z: the same knots, F and z values.
TEST(SplineGridFit, OpenParametricFormMatchesScipyRegridOfHeight) {
  std::vector<GridCase> cases = gridCases();
  const std::vector<int> picks = {1, 2, 7, 8, 11, 12, 22};
  Json req = Json::array();
  for (int i : picks) {
    const GridCase& c = cases[i];
    Json j = Json::object();
    j.set("kind", "regrid").set("u", Json::numbers(c.u.begin(), c.u.end())).set("v", Json::numbers(c.v.begin(), c.v.end()));
    Json z = Json::array();
    for (size_t r = 0; r < c.u.size(); ++r)
      z.push(Json::numbers(c.z.begin() + r * c.v.size(), c.z.begin() + (r + 1) * c.v.size()));
    j.set("z", z).set("s", c.s);
    req.push(j);
  }
  std::string error;
  Json answers = bf::test::runScipyReference(req, "grid_parametric", &error);
  ASSERT_TRUE(answers.isArray()) << error;
  std::printf("%-36s %9s %11s %11s %11s %11s\n", "case", "knots", "knot diff", "F rel diff", "z diff", "x,y diff");
  for (size_t n = 0; n < picks.size(); ++n) {
    const GridCase& c = cases[picks[n]];
    std::vector<double> xyz;
    for (size_t i = 0; i < c.u.size(); ++i)
      for (size_t j = 0; j < c.v.size(); ++j)
        xyz.insert(xyz.end(), {2.0 * c.u[i] - 1.0, -0.5 * c.v[j] + 3.0, c.z[i * c.v.size() + j]});
    bf::GridSurfaceFitOptions o;
    o.smoothing = c.s;
    auto fit = bf::fitGridSurface(c.u, c.v, xyz, 3, o);
    ASSERT_TRUE(fit) << fit.message();
    const Json& a = answers[n];
    auto tu = numbers(*a.find("knots_u")), tv = numbers(*a.find("knots_v"));
    ASSERT_EQ(tu.size(), fit->knotsU.size()) << c.name;
    ASSERT_EQ(tv.size(), fit->knotsV.size()) << c.name;
    double knotDiff = 0.0;
    for (size_t j = 0; j < tu.size(); ++j) knotDiff = std::max(knotDiff, std::abs(tu[j] - fit->knotsU[j]));
    for (size_t j = 0; j < tv.size(); ++j) knotDiff = std::max(knotDiff, std::abs(tv[j] - fit->knotsV[j]));
    const double fpRef = a.find("residual")->asNumber();
    const double fpRel = std::abs(fit->residual - fpRef) / std::max(std::abs(fpRef), 1e-300);
    auto [lo, hi] = std::minmax_element(c.z.begin(), c.z.end());
    double zDiff = 0.0, xyDiff = 0.0;
    const Json& values = *a.find("values");
    for (size_t i = 0; i < c.u.size(); ++i)
      for (size_t j = 0; j < c.v.size(); ++j) {
        const Eigen::VectorXd p = bf::evaluateSurface(*fit, c.u[i], c.v[j]);
        zDiff = std::max(zDiff, std::abs(p[2] - values[i][j].asNumber()));
        xyDiff = std::max({xyDiff, std::abs(p[0] - (2.0 * c.u[i] - 1.0)), std::abs(p[1] - (-0.5 * c.v[j] + 3.0))});
      }
    char knots[32];
    std::snprintf(knots, sizeof knots, "%zu,%zu", tu.size(), tv.size());
    std::printf("%-36s %9s %11.3g %11.3g %11.3g %11.3g\n", c.name.c_str(), knots, knotDiff, c.s > 0 ? fpRel : fit->residual,
                zDiff / (*hi - *lo), xyDiff);
    EXPECT_LT(knotDiff, 1e-11) << c.name;
    if (c.s > 0) EXPECT_LT(fpRel, 1e-6) << c.name;
    EXPECT_LT(zDiff, 1e-8 * (*hi - *lo)) << c.name;
    EXPECT_LT(xyDiff, 1e-10) << c.name;
  }
}

// Grid over [0, 2 pi] x [v0, v1] (including the closing lines) of P(u, v) in R^3.
template <class F>
void sampleGrid(int nu, int nv, double v0, double v1, bool periodicV, F P, std::vector<double>& u, std::vector<double>& v,
                std::vector<double>& xyz) {
  u.clear();
  v.clear();
  xyz.clear();
  for (int i = 0; i < nu; ++i) u.push_back(2 * M_PI * i / (nu - 1));
  for (int j = 0; j < nv; ++j) v.push_back(periodicV ? 2 * M_PI * j / (nv - 1) : v0 + (v1 - v0) * j / (nv - 1));
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      // The closing lines repeat the first ones exactly, as parsur expects.
      const Eigen::Vector3d p = P(i == nu - 1 ? u[0] : u[i], periodicV && j == nv - 1 ? v[0] : v[j]);
      xyz.insert(xyz.end(), {p[0], p[1], p[2]});
    }
}

// Value and first and second partial derivatives agree across the seam u = 2 pi ~ 0 (v = 2 pi ~ 0).
double seamMismatch(const bf::BSplineSurface& s, bool inU) {
  double worst = 0.0;
  for (int q = 0; q <= 16; ++q) {
    const double w = (inU ? s.vBegin() : s.uBegin()) + ((inU ? s.vEnd() - s.vBegin() : s.uEnd() - s.uBegin())) * q / 16.0;
    for (int du = 0; du <= 2; ++du)
      for (int dv = 0; du + dv <= 2; ++dv) {
        const Eigen::VectorXd a = inU ? bf::evaluateSurface(s, s.uBegin(), w, du, dv) : bf::evaluateSurface(s, w, s.vBegin(), du, dv);
        // Just inside the end of the domain (the end itself belongs to the last interval).
        const double end = (inU ? s.uEnd() : s.vEnd()) * (1 - 1e-15);
        const Eigen::VectorXd b = inU ? bf::evaluateSurface(s, end, w, du, dv) : bf::evaluateSurface(s, w, end, du, dv);
        worst = std::max(worst, (a - b).norm() / std::max(1.0, a.norm()));
      }
  }
  return worst;
}

// Worst |k - true| / scale of the principal curvatures (outward normal) over
// the whole periodic domain, seams included, and beyond it (evaluation wraps).
template <class Truth>
double curvatureError(const bf::BSplineSurface& s, Truth truth, double scale, int samples) {
  double worst = 0.0;
  for (int i = 0; i <= samples; ++i)
    for (int j = 0; j <= samples; ++j) {
      // u runs a little past 2 pi to exercise the wrap.
      const double u = s.uBegin() + (s.uEnd() - s.uBegin()) * (1.1 * i / samples);
      const double v = s.vBegin() + (s.vEnd() - s.vBegin()) * (double(j) / samples);
      auto g = bf::surfaceGeometry(s, u, v);
      EXPECT_TRUE(g) << g.message();
      if (!g) return INFINITY;
      double k1 = g->k1, k2 = g->k2;
      const auto [t1, t2, outward] = truth(u, v);
      if (g->normal.dot(outward) < 0) {
        std::swap(k1, k2);
        k1 = -k1;
        k2 = -k2;
      }
      worst = std::max({worst, std::abs(k1 - t1) / scale, std::abs(k2 - t2) / scale});
    }
  return worst;
}

// parsur periodic in both directions: a torus (R = 3, r = 1).  Principal
// curvatures against the outward normal: 1/r around the tube and
// cos v / (R + r cos v) around the axis.  Curvature is a second derivative:
// a deviation delta between knots h apart changes it by ~ delta (pi/h)^2, so
// a whole closed surface needs a far smaller S' than a small patch (here
// S' = 1e-9 leaves deviations ~1e-5 and curvatures within 0.3 %; S' = 1e-7
// already gives ~2 %, in the interior as much as at the seams).
TEST(SplineGridFit, PeriodicTorusCurvature) {
  const double R = 3.0, r = 1.0;
  auto torus = [&](double u, double v) {
    return Eigen::Vector3d((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
  };
  auto truth = [&](double u, double v) {
    const Eigen::Vector3d outward(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
    return std::make_tuple(1.0 / r, std::cos(v) / (R + r * std::cos(v)), outward);
  };
  std::vector<double> u, v, xyz;
  sampleGrid(61, 41, 0, 0, true, torus, u, v, xyz);
  for (double relative : {0.0, 1e-9}) {
    bf::GridSurfaceFitOptions o;
    o.periodicU = o.periodicV = true;
    o.smoothing = relative;
    o.relativeSmoothing = true;
    auto fit = bf::fitGridSurface(u, v, xyz, 3, o);
    ASSERT_TRUE(fit) << fit.message();
    EXPECT_TRUE(fit->periodicU && fit->periodicV);
    double dataError = 0.0;
    for (size_t i = 0; i < u.size(); ++i)
      for (size_t j = 0; j < v.size(); ++j)
        dataError = std::max(dataError, (bf::evaluateSurface(*fit, u[i], v[j]) -
                                         Eigen::Map<const Eigen::Vector3d>(&xyz[(i * v.size() + j) * 3])).norm());
    const double error = curvatureError(*fit, truth, 1.0 / r, 40);
    const double seam = std::max(seamMismatch(*fit, true), seamMismatch(*fit, false));
    std::printf("torus S'=%g: %zu x %zu knots, p = %.3g, F = %.3g, max data deviation %.3g, curvature error / (1/r) "
                "%.3g, seam mismatch %.3g\n", relative, fit->knotsU.size(), fit->knotsV.size(), fit->smoothingP,
                fit->residual, dataError, error, seam);
    if (relative > 0.0) EXPECT_TRUE(std::isfinite(fit->smoothingP)) << "expected a smoothing spline";
    if (relative == 0.0) EXPECT_LT(dataError, 1e-10);
    EXPECT_LT(error, 0.01) << relative;
    EXPECT_LT(seam, 1e-9) << relative;
  }
}

// parsur periodic in u only: a cylinder r = 2 over z in [0, 5].
TEST(SplineGridFit, PeriodicCylinderCurvature) {
  const double r = 2.0;
  auto cylinder = [&](double a, double z) { return Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z); };
  auto truth = [&](double a, double) {
    return std::make_tuple(1.0 / r, 0.0, Eigen::Vector3d(std::cos(a), std::sin(a), 0.0));
  };
  std::vector<double> u, v, xyz;
  sampleGrid(49, 21, 0.0, 5.0, false, cylinder, u, v, xyz);
  for (double relative : {0.0, 1e-9, 1e-8}) {
    bf::GridSurfaceFitOptions o;
    o.periodicU = true;
    o.smoothing = relative;
    o.relativeSmoothing = true;
    auto fit = bf::fitGridSurface(u, v, xyz, 3, o);
    ASSERT_TRUE(fit) << fit.message();
    EXPECT_TRUE(fit->periodicU && !fit->periodicV);
    const double error = curvatureError(*fit, truth, 1.0 / r, 40);
    const double seam = seamMismatch(*fit, true);
    std::printf("cylinder S'=%g: %zu x %zu knots, p = %.3g, F = %.3g, curvature error / (1/r) %.3g, seam mismatch "
                "%.3g\n", relative, fit->knotsU.size(), fit->knotsV.size(), fit->smoothingP, fit->residual, error, seam);
    EXPECT_LT(error, 0.01) << relative;
    EXPECT_LT(seam, 1e-9) << relative;
  }
}

// Dense reference for one direction: the observation matrix of the used grid
// lines and the 1/p-weighted jump rows, on the independent coefficients
// (periodic columns wrapped), as Dierckx writes E = [A; B/p].
Eigen::MatrixXd denseDirection(const std::vector<double>& t, int k, bool periodic, const std::vector<double>& x,
                               double p) {
  const int n = static_cast<int>(t.size());
  const int nc = periodic ? n - 2 * k - 1 : n - k - 1;
  const int used = static_cast<int>(x.size()) - (periodic ? 1 : 0);
  const std::vector<double> jumps = bf::derivativeJumps(t, k);
  const int rows = static_cast<int>(jumps.size()) / (k + 2);
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(used + rows, nc);
  for (int i = 0; i < used; ++i) {
    const int l = bf::findKnotSpan(t, k, x[i]);
    double h[8];
    bf::evaluateBasis(t, k, x[i], l, h);
    for (int q = 0; q <= k; ++q) E(i, (l - k + q) % nc) += h[q];
  }
  for (int r = 0; r < rows; ++r)
    for (int q = 0; q < k + 2; ++q) E(used + r, (r + q) % nc) += jumps[r * (k + 2) + q] / p;
  return E;
}

// The fast solver (data factored once, p solved on the triangles) against a
// dense least-squares solve of the whole Kronecker system
// (Ey (x) Ex) vec C = vec [Z 0; 0 0], at the knots and p of a fit, periodic
// and open; and the residual F the fit reports against its values at the data.
TEST(SplineGridFit, SmoothingSolvesTheKroneckerSystem) {
  for (int mode = 0; mode < 4; ++mode) {
    const bool pu = mode & 1, pv = mode & 2;
    std::vector<double> u, v, xyz;
    TestNoise rng(11 + mode);
    sampleGrid(17, 13, -1.0, 2.0, pv,
               [&](double a, double b) {
                 return Eigen::Vector3d((3 + std::cos(b)) * std::cos(a), (3 + std::cos(b)) * std::sin(a),
                                        std::sin(b) + 0.3 * std::sin(2 * a));
               },
               u, v, xyz);
    // Noise (the closing lines keep repeating the first ones).
    for (size_t i = 0; i < u.size(); ++i)
      for (size_t j = 0; j < v.size(); ++j)
        for (int d = 0; d < 3; ++d) {
          const size_t si = pu && i + 1 == u.size() ? 0 : i, sj = pv && j + 1 == v.size() ? 0 : j;
          if (si == i && sj == j) xyz[(i * v.size() + j) * 3 + d] += 0.02 * rng.next();
          else xyz[(i * v.size() + j) * 3 + d] = xyz[(si * v.size() + sj) * 3 + d];
        }
    bf::GridSurfaceFitOptions o;
    o.periodicU = pu;
    o.periodicV = pv;
    o.smoothing = 0.05;
    auto fit = bf::fitGridSurface(u, v, xyz, 3, o);
    ASSERT_TRUE(fit) << fit.message();
    ASSERT_TRUE(std::isfinite(fit->smoothingP)) << "mode " << mode << ": expected a smoothing spline";
    const Eigen::MatrixXd Ex = denseDirection(fit->knotsU, 3, pu, u, fit->smoothingP);
    const Eigen::MatrixXd Ey = denseDirection(fit->knotsV, 3, pv, v, fit->smoothingP);
    const int usedU = static_cast<int>(u.size()) - pu, usedV = static_cast<int>(v.size()) - pv;
    Eigen::MatrixXd K(Ex.rows() * Ey.rows(), Ex.cols() * Ey.cols());
    for (int a = 0; a < Ex.rows(); ++a)
      for (int b = 0; b < Ey.rows(); ++b)
        for (int c = 0; c < Ex.cols(); ++c)
          for (int e = 0; e < Ey.cols(); ++e) K(a * Ey.rows() + b, c * Ey.cols() + e) = Ex(a, c) * Ey(b, e);
    const int ncvFull = fit->coefficientsV();
    double worst = 0.0, scale = 0.0, direct = 0.0;
    for (int d = 0; d < 3; ++d) {
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(K.rows());
      for (int i = 0; i < usedU; ++i)
        for (int j = 0; j < usedV; ++j) rhs(i * Ey.rows() + j) = xyz[(i * v.size() + j) * 3 + d];
      const Eigen::VectorXd c = K.colPivHouseholderQr().solve(rhs);
      for (int a = 0; a < Ex.cols(); ++a)
        for (int e = 0; e < Ey.cols(); ++e) {
          const double ours = fit->coefficients[(static_cast<size_t>(a) * ncvFull + e) * 3 + d];
          worst = std::max(worst, std::abs(ours - c(a * Ey.cols() + e)));
          scale = std::max(scale, std::abs(c(a * Ey.cols() + e)));
        }
    }
    for (int i = 0; i < usedU; ++i)
      for (int j = 0; j < usedV; ++j)
        direct += (bf::evaluateSurface(*fit, u[i], v[j]) - Eigen::Map<const Eigen::Vector3d>(&xyz[(i * v.size() + j) * 3]))
                      .squaredNorm();
    const double fRel = std::abs(direct - fit->residual) / direct;
    std::printf("periodic u=%d v=%d: knots %zu x %zu, p = %.4g, max coefficient difference / max %.3g, "
                "F vs values at the data %.3g\n", pu, pv, fit->knotsU.size(), fit->knotsV.size(), fit->smoothingP,
                worst / scale, fRel);
    EXPECT_LT(worst, 1e-10 * scale) << "mode " << mode;
    EXPECT_LT(fRel, 1e-10) << "mode " << mode;
  }
}

// A periodic grid without its closing line is a user error, not a silently wrong period.
TEST(SplineGridFit, PeriodicNeedsClosingLine) {
  std::vector<double> u, v, xyz;
  sampleGrid(13, 9, 0.0, 1.0, false,
             [](double a, double z) { return Eigen::Vector3d(std::cos(a), std::sin(a), z); }, u, v, xyz);
  bf::GridSurfaceFitOptions o;
  o.periodicU = true;
  EXPECT_TRUE(bf::fitGridSurface(u, v, xyz, 3, o));
  o.periodicV = true;
  auto bad = bf::fitGridSurface(u, v, xyz, 3, o);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.message().find("closing line"), std::string::npos) << bad.message();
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
