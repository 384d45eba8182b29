// Contour stacks cut from analytic solids, and distances between a mesh and the
// analytic surface, for the reconstruction tests (analytic truth, not the
// code's own output).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <unordered_map>
#include <vector>

#include <Eigen/Dense>

#include "contours/contour_nesting.h"
#include "contours/contour_stack.h"
#include "contours/marching_squares.h"
#include "surfaces/triangle_mesh.h"

namespace bf::test {

// A solid {f < 0} with f a signed distance (exact for spheres, tori and
// capsules; min/max of them for unions and shells) in a box.
struct AnalyticSolid {
  std::function<double(const Eigen::Vector3d&)> f;
  Eigen::Vector3d lo, hi;
  int components = 1;
  int genus = 0;  // total over components
  int cavities = 0;  // components bounding a hole of the solid
};

inline double sphereSdf(const Eigen::Vector3d& p, const Eigen::Vector3d& c, double r) { return (p - c).norm() - r; }
// Torus around the axis `axis` through c.
inline double torusSdf(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Vector3d& axis, double R,
                       double r) {
  const Eigen::Vector3d d = p - c;
  const double h = d.dot(axis);
  const double q = (d - h * axis).norm() - R;
  return std::sqrt(q * q + h * h) - r;
}
inline double capsuleSdf(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm() - r;
}

// Sections z = lo.z + (k + 0.5) * spacing (never exactly at an extremum),
// contours by marching squares of -f at `step`, normalized as the reader does.
inline ContourStack stackFromSolid(const AnalyticSolid& s, double spacing, double step) {
  ContourStack stack;
  stack.name = "analytic";
  const int n = static_cast<int>(std::floor((s.hi.z() - s.lo.z()) / spacing));
  for (int k = 0; k < n; ++k) {
    const double z = s.lo.z() + (k + 0.5) * spacing;
    SampleGrid g;
    g.step = step;
    g.u0 = s.lo.x() - 2 * step;
    g.v0 = s.lo.y() - 2 * step;
    g.nx = static_cast<int>((s.hi.x() - s.lo.x()) / step) + 5;
    g.ny = static_cast<int>((s.hi.y() - s.lo.y()) / step) + 5;
    g.values.resize(static_cast<size_t>(g.nx) * g.ny);
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        g.values[i + static_cast<size_t>(g.nx) * j] =
            static_cast<float>(-s.f(Eigen::Vector3d(g.u0 + i * step, g.v0 + j * step, z)));
    Section sec;
    sec.offset = z;
    sec.contours = marchingSquares(g, 0.0);
    normalizeSection(sec);
    stack.sections.push_back(std::move(sec));
  }
  return stack;
}

// Points on {f = 0}: bisection on the edges of a grid of spacing `g` that change sign.
inline std::vector<Eigen::Vector3d> sampleSurface(const AnalyticSolid& s, double g) {
  std::vector<Eigen::Vector3d> out;
  const Eigen::Vector3d lo = s.lo.array() - g, hi = s.hi.array() + g;
  const Eigen::Vector3i n = ((hi - lo) / g).array().ceil().cast<int>();
  for (int k = 0; k <= n.z(); ++k)
    for (int j = 0; j <= n.y(); ++j)
      for (int i = 0; i <= n.x(); ++i) {
        const Eigen::Vector3d p = lo + g * Eigen::Vector3d(i, j, k);
        const double fp = s.f(p);
        for (int a = 0; a < 3; ++a) {
          Eigen::Vector3d q = p;
          q[a] += g;
          const double fq = s.f(q);
          if ((fp < 0) == (fq < 0)) continue;
          Eigen::Vector3d x0 = p, x1 = q;
          for (int it = 0; it < 40; ++it) {
            const Eigen::Vector3d m = 0.5 * (x0 + x1);
            ((s.f(m) < 0) == (fp < 0) ? x0 : x1) = m;
          }
          out.push_back(0.5 * (x0 + x1));
        }
      }
  return out;
}

inline double pointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

// Symmetric Hausdorff distance between a mesh and surface samples: mesh ->
// samples over vertices, edge midpoints and centroids (nearest sample: an
// over-estimate by at most the sample spacing), samples -> mesh exactly by
// point-triangle distance.  Uniform hash grids of cell `cell` keep it near linear.
inline double hausdorff(const TriangleMesh& m, const std::vector<Eigen::Vector3d>& samples, double cell) {
  auto cellOf = [&](const Eigen::Vector3d& p) { return Eigen::Vector3i((p / cell).array().floor().cast<int>()); };
  auto keyOf = [&](const Eigen::Vector3i& c) {
    return (static_cast<long long>(c.x()) * 73856093LL) ^ (static_cast<long long>(c.y()) * 19349663LL) ^
           (static_cast<long long>(c.z()) * 83492791LL);
  };
  std::unordered_map<long long, std::vector<int>> sampleGrid, triGrid;
  for (size_t i = 0; i < samples.size(); ++i) sampleGrid[keyOf(cellOf(samples[i]))].push_back(static_cast<int>(i));
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    Eigen::Vector3d lo = m.vertices[m.triangles[t][0]], hi = lo;
    for (int c = 1; c < 3; ++c) {
      lo = lo.cwiseMin(m.vertices[m.triangles[t][c]]);
      hi = hi.cwiseMax(m.vertices[m.triangles[t][c]]);
    }
    const Eigen::Vector3i a = cellOf(lo), b = cellOf(hi);
    for (int z = a.z(); z <= b.z(); ++z)
      for (int y = a.y(); y <= b.y(); ++y)
        for (int x = a.x(); x <= b.x(); ++x) triGrid[keyOf({x, y, z})].push_back(static_cast<int>(t));
  }
  // Search growing shells of cells until the best distance is certainly found.
  auto nearest = [&](const Eigen::Vector3d& p, bool toSamples) {
    const Eigen::Vector3i c = cellOf(p);
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < 64; ++r) {
      for (int z = -r; z <= r; ++z)
        for (int y = -r; y <= r; ++y)
          for (int x = -r; x <= r; ++x) {
            if (std::max({std::abs(x), std::abs(y), std::abs(z)}) != r) continue;
            const auto& grid = toSamples ? sampleGrid : triGrid;
            auto it = grid.find(keyOf(c + Eigen::Vector3i(x, y, z)));
            if (it == grid.end()) continue;
            for (int i : it->second) {
              const double d = toSamples ? (samples[i] - p).norm()
                                         : pointTriangleDistance(p, m.vertices[m.triangles[i][0]],
                                                                 m.vertices[m.triangles[i][1]],
                                                                 m.vertices[m.triangles[i][2]]);
              best = std::min(best, d);
            }
          }
      if (best <= r * cell) break;
    }
    return best;
  };
  double h = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    for (const Eigen::Vector3d& p : {a, Eigen::Vector3d(0.5 * (a + b)), Eigen::Vector3d((a + b + c) / 3.0)})
      h = std::max(h, nearest(p, true));
  }
  for (const auto& s : samples) h = std::max(h, nearest(s, false));
  return h;
}

}  // namespace bf::test
