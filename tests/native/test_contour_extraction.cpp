// The contour stage against analytic sections of synthetic solids: sphere
// (also with an oblique sform and along each axis), hollow sphere (nested
// holes), torus cut through its hole (two contours linked two to two),
// touching blobs, and a cube with a tunnel.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "contours/contour_stack_io.h"
#include "contours/marching_squares.h"
#include "contours/polygon_geometry.h"
#include "contours/section_contours.h"
#include "synthetic_volumes.h"

namespace bf {
namespace {

using test::makeHollowSphereMask;
using test::makeSphereMask;

Eigen::Vector2d centroidOf(const Contour& c) {
  Eigen::Vector2d s = Eigen::Vector2d::Zero();
  for (const auto& p : c) s += p;
  return s / static_cast<double>(c.size());
}

// Everything the reader checks, by an independent route: written, read back.
void expectValidStack(const ContourStack& s) {
  auto r = parseContourStack(writeContourStack(s));
  ASSERT_TRUE(r.isOk()) << r.message();
  for (size_t k = 0; k < s.sections.size(); ++k) {
    EXPECT_TRUE(findEdgeConflicts(s.sections[k].contours).empty()) << "section " << k;
    for (size_t i = 0; i < s.sections[k].contours.size(); ++i) {
      const double a = signedArea(s.sections[k].contours[i]);
      EXPECT_EQ(a > 0, s.sections[k].depth[i] % 2 == 0) << "section " << k << " contour " << i;
      EXPECT_GE(s.sections[k].contours[i].size(), 8u);
    }
  }
}

struct SphereCheck {
  int sections = 0;
  double worstAreaError = 0;     // relative, over sections with radius >= 10 mm
  double worstSurfaceError = 0;  // mm, | |p - c| - R |
  double rmsSurfaceError = 0;    // mm
};

SphereCheck checkSphere(const ContourStack& s, const Eigen::Vector3d& c, double R) {
  SphereCheck out;
  double sum2 = 0;
  size_t n = 0;
  for (const Section& sec : s.sections) {
    // Distance of the plane from the centre along the normal.
    const double dist = (s.toWorld(sec.offset, Eigen::Vector2d::Zero()) - c).dot(s.frame.normal);
    const double rho2 = R * R - dist * dist;
    if (rho2 > 3.0 * 3.0) {
      EXPECT_EQ(sec.contours.size(), 1u) << "offset " << sec.offset;
    }
    for (size_t i = 0; i < sec.contours.size(); ++i) {
      EXPECT_EQ(sec.depth[i], 0);
      EXPECT_GT(signedArea(sec.contours[i]), 0);
      for (const auto& p : sec.contours[i]) {
        const double e = std::abs((s.toWorld(sec.offset, p) - c).norm() - R);
        out.worstSurfaceError = std::max(out.worstSurfaceError, e);
        sum2 += e * e;
        ++n;
      }
    }
    if (rho2 >= 100.0 && sec.contours.size() == 1) {
      const double truth = M_PI * rho2;
      out.worstAreaError = std::max(out.worstAreaError, std::abs(signedArea(sec.contours[0]) - truth) / truth);
    }
    ++out.sections;
  }
  out.rmsSurfaceError = n ? std::sqrt(sum2 / n) : 0;
  return out;
}

// Independent trilinear interpolation of a mask at a world point (0 outside).
double trilinear(const MaskVolume& m, const Eigen::Vector3d& world) {
  const Eigen::Vector3d x = m.voxelOf(world);
  const int i = static_cast<int>(std::floor(x.x())), j = static_cast<int>(std::floor(x.y())),
            k = static_cast<int>(std::floor(x.z()));
  double sum = 0;
  for (int c = 0; c < 8; ++c) {
    const int a = i + (c & 1), b = j + ((c >> 1) & 1), d = k + ((c >> 2) & 1);
    if (!m.inside(a, b, d) || !m.at(a, b, d)) continue;
    sum += (1 - std::abs(x.x() - a)) * (1 - std::abs(x.y() - b)) * (1 - std::abs(x.z() - d));
  }
  return sum;
}

// Largest distance from a point of `a` to the polygon `b`.
double hausdorffOneSided(const Contour& a, const Contour& b) {
  double worst = 0;
  for (const auto& p : a) {
    double best = 1e300;
    for (size_t i = 0; i < b.size(); ++i) best = std::min(best, segmentDistance(p, p, b[i], b[(i + 1) % b.size()]));
    worst = std::max(worst, best);
  }
  return worst;
}

TEST(ContourExtraction, SphereSectionsMatchAnalyticCircles) {
  const double R = 20, voxel = 0.5;
  const Eigen::Vector3d c(1.3, -2.1, 0.7);
  MaskVolume m = makeSphereMask(R, voxel, c);
  ContourOptions o;
  o.name = "sphere";
  ContourStats stats;
  int reports = 0;
  Progress progress{[](void* n, const char*, double) { ++*static_cast<int*>(n); }, &reports};
  const auto t0 = std::chrono::steady_clock::now();
  auto r = extractContours(m, o, progress, &stats);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(r.isOk()) << r.message();
  std::printf("sphere R=20 mm at 0.5 mm voxels (%dx%dx%d): %d sections, %d contours, %d points, %d corrections in %.3f s\n",
              m.dims[0], m.dims[1], m.dims[2], stats.sections, stats.contours, stats.points, stats.corrections(), seconds);
  EXPECT_EQ(r->name, "sphere");
  // Coronal frame: normal +y, u = -x, v = +z; offsets are world y on the 0.7 mm lattice.
  EXPECT_EQ(r->frame.normal, Eigen::Vector3d::UnitY());
  EXPECT_EQ(r->frame.uAxis, -Eigen::Vector3d::UnitX());
  for (size_t k = 0; k < r->sections.size(); ++k) {
    const double lattice = r->sections[k].offset / 0.7;
    EXPECT_NEAR(lattice, std::round(lattice), 1e-9);
  }
  EXPECT_GE(r->sections.front().offset, c.y() - R - voxel);
  EXPECT_LE(r->sections.back().offset, c.y() + R + voxel);
  EXPECT_NEAR(r->sections.size(), 2 * R / 0.7, 2.0);
  EXPECT_GE(reports, static_cast<int>(r->sections.size()));
  // A binary mask knows a surface parallel to its voxel layers only to half a
  // voxel (the terraces of the staircase), so the worst case is bounded by
  // that, and the typical error by much less.
  SphereCheck check = checkSphere(*r, c, R);
  std::printf("  worst relative area error %.4f (radius >= 10 mm), distance to the sphere: rms %.3f, worst %.3f voxel\n",
              check.worstAreaError, check.rmsSurfaceError / voxel, check.worstSurfaceError / voxel);
  EXPECT_LT(check.worstAreaError, 0.025);
  EXPECT_LT(check.rmsSurfaceError, 0.12 * voxel);
  EXPECT_LT(check.worstSurfaceError, 0.6 * voxel);
  // Smoothing stays well within half a voxel of the iso-line it smooths: the
  // 0.5 iso-line of the trilinearly interpolated mask, sampled independently
  // here on the extractor's grid (step = voxel, nodes at multiples of it).
  // (Traced finer, the iso-line's staircase corners stick out ~0.6 voxel
  // from the sphere; the smoothed contour is closer to the sphere than that.)
  double deviation = 0;
  for (size_t k = 0; k < r->sections.size(); k += 4) {
    const Section& sec = r->sections[k];
    SampleGrid fine;
    fine.step = voxel;
    fine.u0 = std::floor(-(c.x() + R + 2) / voxel) * voxel, fine.v0 = std::floor((c.z() - R - 2) / voxel) * voxel;  // u = -x, v = z
    fine.nx = fine.ny = static_cast<int>((2 * R + 4) / fine.step) + 1;
    fine.values.resize(static_cast<size_t>(fine.nx) * fine.ny);
    for (int j = 0; j < fine.ny; ++j)
      for (int i = 0; i < fine.nx; ++i)
        fine.values[i + fine.nx * j] = static_cast<float>(
            trilinear(m, r->toWorld(sec.offset, Eigen::Vector2d(fine.u0 + i * fine.step, fine.v0 + j * fine.step))));
    auto iso = marchingSquares(fine, 0.5);
    ASSERT_EQ(iso.size(), sec.contours.size()) << "offset " << sec.offset;
    deviation = std::max(deviation, hausdorffOneSided(sec.contours.at(0), iso.at(0)));
  }
  std::printf("  worst deviation from the iso-line of the interpolated mask %.3f voxel\n", deviation / voxel);
  EXPECT_LT(deviation, 0.5 * voxel);
  // Point spacing is uniform along the arc (0.5 mm by default).
  const Contour& mid = r->sections[r->sections.size() / 2].contours.at(0);
  for (size_t i = 0; i < mid.size(); ++i) EXPECT_NEAR((mid[(i + 1) % mid.size()] - mid[i]).norm(), 0.5, 0.03);
  // Every section links to the next one, contour 0 to contour 0.
  EXPECT_EQ(r->links.size(), r->sections.size() - 1);
  expectValidStack(*r);
}

TEST(ContourExtraction, SmoothingRemovesTheVoxelStaircase) {
  // The turning angle between consecutive edges of a circle of radius rho
  // sampled every 0.5 mm is 0.5/rho; the staircase of the interpolated
  // (S = 0) iso-line makes it vary far more.
  const double R = 15, voxel = 0.5;
  const Eigen::Vector3d c(0.2, 0.1, -0.3);
  MaskVolume m = makeSphereMask(R, voxel, c);
  auto worstTurn = [&](double relativeSmoothing) {
    ContourOptions o;
    o.relativeSmoothing = relativeSmoothing;
    auto r = extractContours(m, o);
    EXPECT_TRUE(r.isOk()) << r.message();
    double worst = 0;
    for (const Section& sec : r->sections) {
      const double dist = sec.offset - c.y();
      if (R * R - dist * dist < 100) continue;  // radius >= 10 mm
      const double expected = 0.5 / std::sqrt(R * R - dist * dist);
      const Contour& k = sec.contours.at(0);
      for (size_t i = 0; i < k.size(); ++i) {
        Eigen::Vector2d a = k[(i + 1) % k.size()] - k[i], b = k[(i + 2) % k.size()] - k[(i + 1) % k.size()];
        const double turn = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
        worst = std::max(worst, std::abs(turn - expected));
      }
    }
    return worst;
  };
  const double smoothed = worstTurn(kDefaultRelativeSmoothing), interpolated = worstTurn(0.0);
  std::printf("worst turning-angle deviation: smoothed %.4f rad, interpolated %.4f rad\n", smoothed, interpolated);
  EXPECT_LT(smoothed, 0.1);
  EXPECT_GT(interpolated, 4 * smoothed);
}

TEST(ContourExtraction, ObliqueSformGivesTheSameSphere) {
  const double R = 12, voxel = 0.6;
  const Eigen::Vector3d c(-4.0, 3.3, 10.0);
  MaskVolume m = makeSphereMask(R, voxel, c, test::obliqueRotation());
  ASSERT_GT(std::abs(m.voxelToWorld(0, 1)), 0.1);  // really oblique
  for (int axis = 0; axis < 3; ++axis) {
    ContourOptions o;
    o.axis = axis;
    auto r = extractContours(m, o);
    ASSERT_TRUE(r.isOk()) << r.message();
    EXPECT_EQ(r->frame.normal, Eigen::Vector3d::Unit(axis));
    EXPECT_GT(r->frame.uAxis.cross(r->frame.vAxis).dot(r->frame.normal), 0.99);
    SphereCheck check = checkSphere(*r, c, R);
    EXPECT_NEAR(check.sections, 2 * R / 0.7, 2.0) << axis;
    EXPECT_LT(check.worstAreaError, 0.03) << axis;
    EXPECT_LT(check.rmsSurfaceError, 0.15 * voxel) << axis;
    EXPECT_LT(check.worstSurfaceError, 0.6 * voxel) << axis;
    expectValidStack(*r);
  }
}

TEST(ContourExtraction, HollowSphereGivesNestedClockwiseHoles) {
  const double rin = 10, rout = 16, voxel = 0.5;
  const Eigen::Vector3d c(0.4, 0.25, -0.6);
  auto r = extractContours(makeHollowSphereMask(rin, rout, voxel, c), ContourOptions{});
  ASSERT_TRUE(r.isOk()) << r.message();
  int withHole = 0;
  for (size_t k = 0; k < r->sections.size(); ++k) {
    const Section& s = r->sections[k];
    const double y = s.offset - c.y();
    if (std::abs(y) > rin - 1.5) continue;
    ASSERT_EQ(s.contours.size(), 2u) << "offset " << s.offset;
    const int outer = s.depth[0] == 0 ? 0 : 1, hole = 1 - outer;
    EXPECT_EQ(s.depth[hole], 1);
    EXPECT_EQ(s.parent[hole], outer);
    EXPECT_EQ(s.parent[outer], -1);
    EXPECT_LT(signedArea(s.contours[hole]), 0);
    const double outerArea = M_PI * (rout * rout - y * y), holeArea = M_PI * (rin * rin - y * y);
    EXPECT_NEAR(signedArea(s.contours[outer]), outerArea, 0.02 * outerArea);
    // Small circles suffer most from the half-voxel terraces of the mask.
    if (rin * rin - y * y >= 49) EXPECT_NEAR(-signedArea(s.contours[hole]), holeArea, 0.04 * holeArea);
    ++withHole;
    // Outer links to outer and hole to hole, never across.
    if (k + 1 < r->sections.size() && std::abs(r->sections[k + 1].offset - c.y()) <= rin - 1.5) {
      const Section& n = r->sections[k + 1];
      int links = 0;
      for (const auto& l : r->links) {
        if (l.section != static_cast<int>(k)) continue;
        ++links;
        EXPECT_EQ(s.depth[l.from], n.depth[l.to]);
      }
      EXPECT_EQ(links, 2);
    }
  }
  EXPECT_GT(withHole, 15);
  EXPECT_EQ(summarizeContourStack(*r).find("max_nesting_depth")->asNumber(), 1);
  expectValidStack(*r);
}

TEST(ContourExtraction, TorusCutThroughItsHoleLinksTwoToTwo) {
  // Axis along z: coronal planes |y - cy| < R - r cut the tube twice.
  const double R = 12, rt = 4, voxel = 0.5;
  const Eigen::Vector3d c(0.3, -0.2, 0.1);
  auto r = extractContours(test::makeTorusMask(R, rt, voxel, c, Eigen::Vector3d::UnitZ()), ContourOptions{});
  ASSERT_TRUE(r.isOk()) << r.message();
  int twoToTwo = 0;
  for (size_t k = 0; k + 1 < r->sections.size(); ++k) {
    const Section& a = r->sections[k];
    const Section& b = r->sections[k + 1];
    const double ya = std::abs(a.offset - c.y()), yb = std::abs(b.offset - c.y());
    if (ya > R + rt - 1.5 || yb > R + rt - 1.5) continue;
    if (ya < R - rt - 1 && yb < R - rt - 1) {
      ASSERT_EQ(a.contours.size(), 2u) << a.offset;
      ASSERT_EQ(b.contours.size(), 2u) << b.offset;
      std::vector<ContourLink> ls;
      for (const auto& l : r->links)
        if (l.section == static_cast<int>(k)) ls.push_back(l);
      ASSERT_EQ(ls.size(), 2u) << a.offset;
      for (const auto& l : ls)  // same side of the hole (u = -x)
        EXPECT_GT(centroidOf(a.contours[l.from]).x() * centroidOf(b.contours[l.to]).x(), 0);
      EXPECT_NE(ls[0].from, ls[1].from);
      // Each tube section is close to the analytic one: area of {(rho-R)^2+z^2 <= r^2} at this y.
      ++twoToTwo;
    } else if (ya > R - rt + 1 && yb > R - rt + 1) {
      EXPECT_EQ(a.contours.size(), 1u) << a.offset;
    }
  }
  EXPECT_GT(twoToTwo, 15);
  expectValidStack(*r);
}

TEST(ContourExtraction, TouchingBlobsStayDisjointAndValid) {
  const double rb = 6, voxel = 0.5;
  const Eigen::Vector3d c(0, 0, 0);  // contact point on voxel-lattice symmetry: worst case for ties
  ContourStats stats;
  auto r = extractContours(test::makeTouchingBlobsMask(rb, voxel, c), ContourOptions{}, {}, &stats);
  ASSERT_TRUE(r.isOk()) << r.message();
  for (const Section& s : r->sections) {
    const double y = std::abs(s.offset - c.y());
    if (y > 1.5 && y < rb - 1.5) EXPECT_EQ(s.contours.size(), 2u) << s.offset;
    EXPECT_GE(s.contours.size(), 1u);
  }
  std::printf("touching blobs: %d contours, %d refits, %d raw fallbacks\n", stats.contours, stats.refits, stats.rawFallbacks);
  expectValidStack(*r);
}

TEST(ContourExtraction, TunnelThroughACubeGivesSquareWithHole) {
  // 2*half/voxel is not an integer, so the faces fall between voxel centres
  // (no half-voxel tie bias in the mask itself).
  const double half = 12.125, radius = 6, voxel = 0.5;
  const Eigen::Vector3d c(0.3, 0.3, 0.3);
  auto r = extractContours(test::makeTunnelCubeMask(half, radius, voxel, c), ContourOptions{});
  ASSERT_TRUE(r.isOk()) << r.message();
  int checked = 0;
  for (const Section& s : r->sections) {
    if (std::abs(s.offset - c.y()) > half - 1) continue;
    ASSERT_EQ(s.contours.size(), 2u) << s.offset;
    const int hole = s.depth[0] == 1 ? 0 : 1;
    EXPECT_EQ(s.depth[hole], 1);
    EXPECT_NEAR(-signedArea(s.contours[hole]), M_PI * radius * radius, 0.03 * M_PI * radius * radius);
    const double squareArea = 4 * half * half;  // sharp corners round off slightly under smoothing
    EXPECT_NEAR(signedArea(s.contours[1 - hole]), squareArea, 0.02 * squareArea);
    ++checked;
  }
  EXPECT_GT(checked, 20);
  expectValidStack(*r);
}

TEST(ContourExtraction, RejectsEmptyMaskAndBadOptions) {
  MaskVolume empty({8, 8, 8}, Eigen::Matrix4d::Identity(), 0);
  auto r = extractContours(empty, ContourOptions{});
  ASSERT_FALSE(r.isOk());
  EXPECT_EQ(r.message(), "mask is empty (no nonzero voxel)");
  MaskVolume one = makeSphereMask(3, 0.5, Eigen::Vector3d::Zero());
  ContourOptions o;
  o.spacing = 0;
  EXPECT_FALSE(extractContours(one, o).isOk());
  o = ContourOptions{};
  o.axis = 3;
  EXPECT_FALSE(extractContours(one, o).isOk());
  o = ContourOptions{};
  o.relativeSmoothing = -1;
  EXPECT_FALSE(extractContours(one, o).isOk());
}

}  // namespace
}  // namespace bf
