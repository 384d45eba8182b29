// Analytic tests of the principal-direction reparameterization
// (shared/macro/variational_reparameterization.cpp, thesis VI-C) on fitted
// torus and sphere patches: the torus's lines of curvature are its meridians
// and parallels, so the angle of any parameterization to them is known in
// closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>

#include "macro/variational_reparameterization.h"
#include "splines/grid_surface_fit.h"

namespace {

// Torus of centre radius R and tube radius r: T(phi, theta); T_phi x T_theta points outward.
const double kR = 2.0, kr = 1.0;
Eigen::Vector3d torus(double phi, double theta) {
  const double rho = kR + kr * std::cos(theta);
  return {rho * std::cos(phi), rho * std::sin(phi), kr * std::sin(theta)};
}

// The patch region: phi in [0, kDPhi], theta in [kTheta0, kTheta0 + kDTheta] (about 1.4 x 1 in size).
const double kDPhi = 0.5, kTheta0 = -0.5, kDTheta = 1.0;

// (phi, theta) of a parameterization and its partial derivatives in u and v.
struct Chart {
  std::function<Eigen::Vector2d(double, double)> at;
  std::function<Eigen::Matrix2d(double, double)> jacobian;  // columns d/du, d/dv of (phi, theta)
};

// The thesis's sheared example: the patch sampled at (phi + a theta, theta).
// Its u sides are helices, not meridians.
Chart shearedChart(double a) {
  return {[a](double u, double v) {
            const double theta = kTheta0 + kDTheta * v;
            return Eigen::Vector2d(kDPhi * u + a * theta, theta);
          },
          [a](double, double) {
            Eigen::Matrix2d J;
            J << kDPhi, a * kDTheta, 0, kDTheta;
            return J;
          }};
}

// A patch between two meridians and two parallels whose interior parameter
// lines are bent off them: (phi, theta) = the rectangle's + c sin(pi u) sin(pi v) (dPhi, dTheta).
// Its sides are lines of curvature at a uniform speed, so a map fixing them can align it.
Chart bentChart(double c) {
  return {[c](double u, double v) {
            const double b = c * std::sin(M_PI * u) * std::sin(M_PI * v);
            return Eigen::Vector2d(kDPhi * (u + b), kTheta0 + kDTheta * (v + b));
          },
          [c](double u, double v) {
            const double bu = c * M_PI * std::cos(M_PI * u) * std::sin(M_PI * v);
            const double bv = c * M_PI * std::sin(M_PI * u) * std::cos(M_PI * v);
            Eigen::Matrix2d J;
            J << kDPhi * (1 + bu), kDPhi * bv, kDTheta * bu, kDTheta * (1 + bv);
            return J;
          }};
}

// Fit a dim-3 patch over [0,1]^2 to P sampled on a k x k grid (interpolation: the fit is not what is tested).
bf::BSplineSurface fitPatch(const std::function<Eigen::Vector3d(double, double)>& P, int k = 21) {
  std::vector<double> u, v, xyz;
  for (int i = 0; i < k; ++i) u.push_back(static_cast<double>(i) / (k - 1));
  v = u;
  for (double x : u)
    for (double y : v) {
      const Eigen::Vector3d p = P(x, y);
      xyz.insert(xyz.end(), {p[0], p[1], p[2]});
    }
  bf::GridSurfaceFitOptions o;
  o.smoothing = 0;
  auto fit = bf::fitGridSurface(u, v, xyz, 3, o);
  EXPECT_TRUE(fit) << fit.message();
  return *fit;
}

bf::BSplineSurface torusPatch(const Chart& chart) {
  return fitPatch([&](double u, double v) {
    const Eigen::Vector2d pt = chart.at(u, v);
    return torus(pt[0], pt[1]);
  });
}

// principalAlignmentDegrees's measure in closed form on the torus: at each
// cell centre the angles of T_phi phi_u + T_theta theta_u (and the v
// column) to the nearer of the parallel and the meridian, weighted by the
// anisotropy (1/r - cos/(R + r cos)) / (1/r + cos/(R + r cos)) (theta within
// +-pi/2: both positive) times the area element |det J| (R + r cos) r.
double analyticAlignmentDegrees(const Chart& chart, int samples = 24) {
  double sumW = 0, sumWA = 0;
  for (int i = 0; i < samples; ++i)
    for (int j = 0; j < samples; ++j) {
      const double u = (i + 0.5) / samples, v = (j + 0.5) / samples;
      const double theta = chart.at(u, v)[1];
      const double rho = kR + kr * std::cos(theta);
      const Eigen::Matrix2d J = chart.jacobian(u, v);
      auto angle = [&](const Eigen::Vector2d& d) {
        const double along = std::abs(d[0]) * rho, across = std::abs(d[1]) * kr;  // parallel, meridian
        return std::atan2(std::min(along, across), std::max(along, across));
      };
      const double kMeridian = 1 / kr, kParallel = std::cos(theta) / rho;
      const double w =
          (kMeridian - kParallel) / (kMeridian + kParallel) * std::abs(J.determinant()) * rho * kr;
      sumW += w;
      sumWA += w * 0.5 * (angle(J.col(0)) + angle(J.col(1)));
    }
  return sumWA / sumW * 180 / M_PI;
}

double maxBorderError(const bf::GridMap& m) {
  double e = 0;
  for (int i = 0; i < m.n; ++i)
    for (int j = 0; j < m.n; ++j) {
      if (i != 0 && j != 0 && i != m.n - 1 && j != m.n - 1) continue;
      const Eigen::Vector2d r(static_cast<double>(i) / (m.n - 1), static_cast<double>(j) / (m.n - 1));
      e = std::max(e, (m.nodes[i * m.n + j] - r).cwiseAbs().maxCoeff());
    }
  return e;
}

double maxDisplacement(const bf::GridMap& m) {
  double e = 0;
  for (int i = 0; i < m.n; ++i)
    for (int j = 0; j < m.n; ++j) {
      const Eigen::Vector2d r(static_cast<double>(i) / (m.n - 1), static_cast<double>(j) / (m.n - 1));
      e = std::max(e, (m.nodes[i * m.n + j] - r).norm());
    }
  return e;
}

// An independent check of one-to-one: every small triangle of a fine grid
// through the map keeps its orientation.
bool mapKeepsOrientation(const bf::GridMap& m, int k = 96) {
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      const double u0 = static_cast<double>(i) / k, u1 = (i + 1.0) / k;
      const double v0 = static_cast<double>(j) / k, v1 = (j + 1.0) / k;
      const Eigen::Vector2d a = m(u0, v0), b = m(u1, v0), c = m(u1, v1), d = m(u0, v1);
      auto cross = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r) {
        return (q - p)[0] * (r - p)[1] - (q - p)[1] * (r - p)[0];
      };
      if (!(cross(a, b, c) > 0) || !(cross(a, c, d) > 0)) return false;
    }
  return true;
}

// Processor time per call (the code is single-threaded; the machine is shared by parallel builds, so wall
// time would measure them too).
double millisecondsPerRun(const bf::BSplineSurface& patch, int runs = 10) {
  const std::clock_t t0 = std::clock();
  for (int k = 0; k < runs; ++k) {
    auto r = bf::reparameterizeAlongPrincipalDirections(patch);
    EXPECT_TRUE(r);
  }
  return 1000.0 * static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC / runs;
}

TEST(MacroReparameterization, MeasureMatchesTheTorusInClosedForm) {
  // Sheared by a = 0.3: d/du runs along a parallel, d/dv at atan(a (R + r cos theta) / r) (about 40 deg)
  // to the meridian.
  for (double a : {0.0, 0.3}) {
    const Chart chart = shearedChart(a);
    const double measured = bf::principalAlignmentDegrees(torusPatch(chart));
    const double truth = analyticAlignmentDegrees(chart);
    std::printf("sheared torus a = %.1f: alignment %.3f deg, closed form %.3f deg\n", a, measured, truth);
    EXPECT_NEAR(measured, truth, 0.2) << "a = " << a;
  }
  const Chart bent = bentChart(0.2);
  const double measured = bf::principalAlignmentDegrees(torusPatch(bent)),
               truth = analyticAlignmentDegrees(bent);
  std::printf("bent torus c = 0.2: alignment %.3f deg, closed form %.3f deg\n", measured, truth);
  EXPECT_NEAR(measured, truth, 0.2);
}

TEST(MacroReparameterization, BentTorusPatchIsAlignedWithoutFolding) {
  const Chart chart = bentChart(0.2);
  const bf::BSplineSurface patch = torusPatch(chart);
  auto r = bf::reparameterizeAlongPrincipalDirections(patch);
  ASSERT_TRUE(r) << r.message();
  std::printf(
      "bent torus: alignment %.2f -> %.2f deg, min Jacobian ratio %.3f, %d sweeps, energy %.5f -> %.5f, "
      "%.2f ms per patch\n",
      r->alignmentBeforeDeg, r->alignmentAfterDeg, r->minJacobianRatio, r->sweeps, r->energyBefore,
      r->energyAfter, millisecondsPerRun(patch));
  EXPECT_NEAR(r->alignmentBeforeDeg, analyticAlignmentDegrees(chart), 0.2);
  EXPECT_GT(r->alignmentBeforeDeg, 10);
  EXPECT_LT(r->alignmentAfterDeg, r->alignmentBeforeDeg / 3);
  // What the caller does next: sample the surface through the map, fit again, measure the new patch as is.
  const bf::BSplineSurface refit = fitPatch(
      [&](double u, double v) {
        const Eigen::Vector2d xi = r->map(u, v), pt = chart.at(xi[0], xi[1]);
        return torus(pt[0], pt[1]);
      },
      33);
  const double refitDeg = bf::principalAlignmentDegrees(refit);
  std::printf("bent torus refitted through the map: alignment %.2f deg\n", refitDeg);
  EXPECT_LT(refitDeg, r->alignmentBeforeDeg / 3);
  EXPECT_LT(r->energyAfter, r->energyBefore);
  EXPECT_GT(r->minJacobianRatio, 0.05);
  EXPECT_TRUE(mapKeepsOrientation(r->map));
  EXPECT_EQ(maxBorderError(r->map), 0.0);
}

TEST(MacroReparameterization, HelicalSidesLimitTheShearedTorus) {
  // Sampled at (phi + a theta, theta), the u sides are helices and every u
  // line must join the fixed points at its ends, a shear apart: the interior
  // can only trade slant for kinks, so nothing much is to be gained.
  const bf::BSplineSurface patch = torusPatch(shearedChart(0.3));
  auto r = bf::reparameterizeAlongPrincipalDirections(patch);
  ASSERT_TRUE(r) << r.message();
  std::printf(
      "sheared torus a = 0.3: alignment %.2f -> %.2f deg, min Jacobian ratio %.3f, %d sweeps, %.2f ms\n",
      r->alignmentBeforeDeg, r->alignmentAfterDeg, r->minJacobianRatio, r->sweeps, millisecondsPerRun(patch));
  EXPECT_LT(r->alignmentAfterDeg, r->alignmentBeforeDeg + 0.5);
  EXPECT_LT(r->energyAfter, r->energyBefore);
  EXPECT_GT(r->minJacobianRatio, 0.05);
  EXPECT_TRUE(mapKeepsOrientation(r->map));
  EXPECT_EQ(maxBorderError(r->map), 0.0);
}

TEST(MacroReparameterization, AlignedTorusPatchStaysAligned) {
  const bf::BSplineSurface patch = torusPatch(shearedChart(0.0));
  auto r = bf::reparameterizeAlongPrincipalDirections(patch);
  ASSERT_TRUE(r) << r.message();
  const double moved = maxDisplacement(r->map);
  std::printf("aligned torus: alignment %.3f -> %.3f deg, largest node move %.4f, %d sweeps, %.2f ms\n",
              r->alignmentBeforeDeg, r->alignmentAfterDeg, moved, r->sweeps, millisecondsPerRun(patch));
  EXPECT_LT(r->alignmentBeforeDeg, 0.1);
  EXPECT_LE(r->alignmentAfterDeg, r->alignmentBeforeDeg + 0.5);
  EXPECT_LT(moved, 0.03);
  EXPECT_EQ(maxBorderError(r->map), 0.0);
}

TEST(MacroReparameterization, UmbilicSphereIsLeftToTheRegularityTerms) {
  // A latitude-longitude patch of the unit sphere, phi in [0, 0.8], theta in [-0.4, 0.4]: anisotropy 0.
  const bf::BSplineSurface patch = fitPatch([](double u, double v) {
    const double phi = 0.8 * u, theta = -0.4 + 0.8 * v;
    return Eigen::Vector3d(std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi), std::sin(theta));
  });
  auto r = bf::reparameterizeAlongPrincipalDirections(patch);
  ASSERT_TRUE(r) << r.message();
  bf::ReparameterizationOptions noAlignment;
  noAlignment.wAlignment = 0;
  auto r0 = bf::reparameterizeAlongPrincipalDirections(patch, noAlignment);
  ASSERT_TRUE(r0) << r0.message();
  double differs = 0;
  for (size_t k = 0; k < r->map.nodes.size(); ++k)
    differs = std::max(differs, (r->map.nodes[k] - r0->map.nodes[k]).norm());
  const double moved = maxDisplacement(r->map);
  std::printf("sphere: largest node move %.4f, %.2g from the map without alignment, %d sweeps, %.2f ms\n",
              moved, differs, r->sweeps, millisecondsPerRun(patch));
  EXPECT_LT(moved, 0.03);
  EXPECT_LT(differs, 1e-3);
  EXPECT_EQ(maxBorderError(r->map), 0.0);

  // Bent like the torus above, the regularity terms do move the nodes, and the alignment still adds nothing.
  const bf::BSplineSurface bent = fitPatch(
      [](double u, double v) {
        const double b = 0.2 * std::sin(M_PI * u) * std::sin(M_PI * v);
        const double phi = 0.8 * (u + b), theta = -0.4 + 0.8 * (v + b);
        return Eigen::Vector3d(std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi),
                               std::sin(theta));
      },
      33);
  // Both run to convergence, so that what differs is the alignment's doing, not where each one stopped.
  bf::ReparameterizationOptions converged;
  converged.tolerance = 1e-10;
  converged.maxSweeps = 200;
  auto rb = bf::reparameterizeAlongPrincipalDirections(bent, converged);
  converged.wAlignment = 0;
  auto rb0 = bf::reparameterizeAlongPrincipalDirections(bent, converged);
  ASSERT_TRUE(rb && rb0);
  double bentDiffers = 0;
  for (size_t k = 0; k < rb->map.nodes.size(); ++k)
    bentDiffers = std::max(bentDiffers, (rb->map.nodes[k] - rb0->map.nodes[k]).norm());
  std::printf("bent sphere: largest node move %.4f, %.2g from the map without alignment, %d sweeps\n",
              maxDisplacement(rb->map), bentDiffers, rb->sweeps);
  EXPECT_GT(maxDisplacement(rb->map), 0.01);
  EXPECT_LT(bentDiffers, 1e-3);
  EXPECT_GT(rb->minJacobianRatio, 0.05);
}

TEST(MacroReparameterization, GridMapIsBilinearAndIdentityWhenEmpty) {
  bf::GridMap id;
  EXPECT_EQ(id(0.3, 0.7), Eigen::Vector2d(0.3, 0.7));
  bf::GridMap m;
  m.n = 3;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.nodes.emplace_back(i / 2.0, j / 2.0);
  m.nodes[4] = {0.6, 0.4};                  // the centre node moved
  const Eigen::Vector2d p = m(0.25, 0.25);  // centre of cell (0, 0): the mean of its corners
  EXPECT_NEAR(p[0], (0 + 0.5 + 0 + 0.6) / 4, 1e-15);
  EXPECT_NEAR(p[1], (0 + 0 + 0.5 + 0.4) / 4, 1e-15);
  EXPECT_EQ(m(1.0, 1.0), Eigen::Vector2d(1.0, 1.0));
}

TEST(MacroReparameterization, RefusesDegenerateInput) {
  const bf::BSplineSurface good = torusPatch(shearedChart(0.0));
  bf::ReparameterizationOptions o;
  for (int lattice : {1, 0, -3}) {
    o.lattice = lattice;
    auto r = bf::reparameterizeAlongPrincipalDirections(good, o);
    EXPECT_FALSE(r);
    EXPECT_NE(r.message().find("lattice"), std::string::npos) << r.message();
  }
  o = {};
  o.wAlignment = -1;
  EXPECT_FALSE(bf::reparameterizeAlongPrincipalDirections(good, o));
  o = {};
  o.minJacobianFraction = 0;
  EXPECT_FALSE(bf::reparameterizeAlongPrincipalDirections(good, o));

  // A cap of the sphere around its pole: the whole side u = 0 is the pole, s_v = 0 there.
  const bf::BSplineSurface cap = fitPatch([](double u, double v) {
    const double polar = 0.6 * u, around = 0.5 * M_PI * v;
    return Eigen::Vector3d(std::sin(polar) * std::cos(around), std::sin(polar) * std::sin(around),
                           std::cos(polar));
  });
  auto r = bf::reparameterizeAlongPrincipalDirections(cap);
  ASSERT_FALSE(r);
  EXPECT_NE(r.message().find("singular"), std::string::npos) << r.message();

  bf::BSplineSurface height = good;
  height.dim = 1;
  EXPECT_FALSE(bf::reparameterizeAlongPrincipalDirections(height));
  bf::BSplineSurface shifted = good;
  for (double& t : shifted.knotsU) t += 1;
  auto rs = bf::reparameterizeAlongPrincipalDirections(shifted);
  ASSERT_FALSE(rs);
  EXPECT_NE(rs.message().find("[0,1]^2"), std::string::npos) << rs.message();
  bf::BSplineSurface broken = good;
  broken.coefficients[7] = std::nan("");
  EXPECT_FALSE(bf::reparameterizeAlongPrincipalDirections(broken));
  broken = good;
  broken.coefficients.pop_back();
  EXPECT_FALSE(bf::reparameterizeAlongPrincipalDirections(broken));

  o = {};
  o.lattice = 2;  // no free node: the identity, measured
  auto r2 = bf::reparameterizeAlongPrincipalDirections(good, o);
  ASSERT_TRUE(r2) << r2.message();
  EXPECT_EQ(r2->map.nodes.size(), 4u);
  EXPECT_EQ(maxDisplacement(r2->map), 0.0);
}

}  // namespace
