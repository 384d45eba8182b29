// Irregular triangle meshes of analytic surfaces for the feature-stage tests,
// and the analytic truth to compare with.
//
// Meshes: points of a parameter grid jittered by up to `jitter` of a cell in
// each direction (a random, not a regular, sampling), triangulated, then made
// Delaunay by edge flips with the intrinsic criterion (flip while the two
// angles opposite an edge sum to more than pi; in the plane this is Lawson's
// algorithm and yields the Delaunay triangulation of the jittered points).  The
// result has valences 4..9 and no grid structure.  Closed convex surfaces start
// from a cube-sphere, so there is no pole.
//
// Truth: every surface is also an implicit F(x) = 0 with grad F pointing to the
// side the triangles face; principal curvatures and directions are the
// eigen-pairs of P Hess(F) P / |grad F| on the tangent plane (P = I - n n^T),
// with F's derivatives by central differences (errors ~1e-7 relative).  Signs
// match features/principal_curvatures.h: convex (bending away from n) positive.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <unordered_map>
#include <vector>

#include "surfaces/triangle_mesh.h"

namespace bf::test {

using Implicit = std::function<double(const Eigen::Vector3d&)>;

struct SurfaceTruth {
  double k1 = 0, k2 = 0;  // k1 >= k2
  Eigen::Vector3d d1, d2, n;
};

inline SurfaceTruth implicitTruth(const Implicit& F, const Eigen::Vector3d& p, double h = 1e-3) {
  Eigen::Vector3d g;
  Eigen::Matrix3d H;
  const double f0 = F(p);
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d ea = Eigen::Vector3d::Unit(a) * h;
    g[a] = (F(p + ea) - F(p - ea)) / (2 * h);
    H(a, a) = (F(p + ea) - 2 * f0 + F(p - ea)) / (h * h);
    for (int b = a + 1; b < 3; ++b) {
      Eigen::Vector3d eb = Eigen::Vector3d::Unit(b) * h;
      H(a, b) = H(b, a) = (F(p + ea + eb) - F(p + ea - eb) - F(p - ea + eb) + F(p - ea - eb)) / (4 * h * h);
    }
  }
  SurfaceTruth t;
  const double gn = g.norm();
  t.n = g / gn;
  Eigen::Vector3d axis = std::abs(t.n.x()) < 0.6 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d b1 = t.n.cross(axis).normalized(), b2 = t.n.cross(b1);
  Eigen::Matrix<double, 3, 2> T;
  T << b1, b2;
  const Eigen::Matrix2d S = T.transpose() * H * T / gn;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(S);
  t.k1 = es.eigenvalues()[1];
  t.k2 = es.eigenvalues()[0];
  t.d1 = (T * es.eigenvectors().col(1)).normalized();
  t.d2 = (T * es.eigenvectors().col(0)).normalized();
  return t;
}

struct TestSurface {
  TriangleMesh mesh;
  std::vector<Eigen::Vector3d> clean;  // noise-free positions (truth is evaluated there)
  Implicit implicit;
  SurfaceTruth truth(int v) const { return implicitTruth(implicit, clean[v]); }
};

// Flip edges until every interior edge is (intrinsically) Delaunay.  Flips that
// would create an existing edge or fold a triangle over are skipped.
inline void delaunayFlips(TriangleMesh& mesh) {
  auto key = [](int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); };
  std::unordered_map<std::uint64_t, int> half;  // directed edge a->b -> triangle
  half.reserve(mesh.triangles.size() * 4);
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t)
    for (int c = 0; c < 3; ++c) half[key(mesh.triangles[t][c], mesh.triangles[t][(c + 1) % 3])] = t;
  std::vector<std::pair<int, int>> stack;
  for (const auto& kv : half) {
    const int a = static_cast<int>(kv.first >> 32), b = static_cast<int>(kv.first & 0xffffffffu);
    if (a < b) stack.push_back({a, b});
  }
  auto angleAt = [&](int c, int a, int b) {
    const Eigen::Vector3d u = mesh.vertices[a] - mesh.vertices[c], w = mesh.vertices[b] - mesh.vertices[c];
    return std::atan2(u.cross(w).norm(), u.dot(w));
  };
  auto third = [&](int t, int a, int b) {
    for (int c = 0; c < 3; ++c)
      if (mesh.triangles[t][c] != a && mesh.triangles[t][c] != b) return mesh.triangles[t][c];
    return -1;
  };
  size_t budget = 50 * half.size();
  while (!stack.empty() && budget-- > 0) {
    auto [a, b] = stack.back();
    stack.pop_back();
    auto i1 = half.find(key(a, b)), i2 = half.find(key(b, a));
    if (i1 == half.end() || i2 == half.end()) continue;
    const int t1 = i1->second, t2 = i2->second;
    const int c = third(t1, a, b), d = third(t2, a, b);
    if (c == d || half.count(key(c, d)) || half.count(key(d, c))) continue;
    if (angleAt(c, a, b) + angleAt(d, a, b) <= M_PI + 1e-12) continue;
    // t1 = (a, b, c), t2 = (b, a, d) -> (a, d, c), (b, c, d); keep orientation.
    const Eigen::Vector3d nOld = (mesh.vertices[b] - mesh.vertices[a]).cross(mesh.vertices[c] - mesh.vertices[a]) +
                                 (mesh.vertices[a] - mesh.vertices[b]).cross(mesh.vertices[d] - mesh.vertices[b]);
    const Eigen::Vector3d n1 = (mesh.vertices[d] - mesh.vertices[a]).cross(mesh.vertices[c] - mesh.vertices[a]);
    const Eigen::Vector3d n2 = (mesh.vertices[c] - mesh.vertices[b]).cross(mesh.vertices[d] - mesh.vertices[b]);
    if (n1.dot(nOld) <= 0 || n2.dot(nOld) <= 0) continue;
    mesh.triangles[t1] = {a, d, c};
    mesh.triangles[t2] = {b, c, d};
    half.erase(key(a, b));
    half.erase(key(b, a));
    half[key(a, d)] = t1;
    half[key(d, c)] = t1;
    half[key(c, a)] = t1;
    half[key(b, c)] = t2;
    half[key(c, d)] = t2;
    half[key(d, b)] = t2;
    for (auto e : {std::pair<int, int>{a, d}, {d, b}, {b, c}, {c, a}})
      stack.push_back({std::min(e.first, e.second), std::max(e.first, e.second)});
  }
}

// Orients every triangle so that its normal agrees with grad F at its centroid.
inline void orientByImplicit(TriangleMesh& mesh, const Implicit& F) {
  for (auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const Eigen::Vector3d centroid = (a + b + c) / 3.0;
    const double h = 1e-4;
    Eigen::Vector3d g;
    for (int k = 0; k < 3; ++k)
      g[k] = F(centroid + Eigen::Vector3d::Unit(k) * h) - F(centroid - Eigen::Vector3d::Unit(k) * h);
    if ((b - a).cross(c - a).dot(g) < 0) std::swap(t[1], t[2]);
  }
}

// A jittered (u, v) grid of nu x nv cells mapped by P; periodic directions wrap.
inline TestSurface parametricSurface(const std::function<Eigen::Vector3d(double, double)>& P, const Implicit& F,
                                     double u0, double u1, double v0, double v1, int nu, int nv, bool periodicU,
                                     bool periodicV, double jitter, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-jitter, jitter);
  const int cu = periodicU ? nu : nu + 1, cv = periodicV ? nv : nv + 1;
  TestSurface s;
  s.implicit = F;
  auto index = [&](int i, int j) { return (periodicU ? i % nu : i) * cv + (periodicV ? j % nv : j); };
  for (int i = 0; i < cu; ++i)
    for (int j = 0; j < cv; ++j) {
      // Boundary rows stay on the boundary (jitter along it only).
      const double ju = (!periodicU && (i == 0 || i == nu)) ? 0.0 : U(rng);
      const double jv = (!periodicV && (j == 0 || j == nv)) ? 0.0 : U(rng);
      const double u = u0 + (u1 - u0) * (i + ju) / nu, v = v0 + (v1 - v0) * (j + jv) / nv;
      s.mesh.vertices.push_back(P(u, v));
    }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const int a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
      s.mesh.triangles.push_back({a, b, c});
      s.mesh.triangles.push_back({a, c, d});
    }
  orientByImplicit(s.mesh, F);
  delaunayFlips(s.mesh);
  s.clean = s.mesh.vertices;
  return s;
}

// A closed convex surface from a jittered cube-sphere (6 n^2 vertices) mapped by `toSurface`.
inline TestSurface cubeSphereSurface(int n, double jitter, unsigned seed,
                                     const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& toSurface,
                                     const Implicit& F) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::map<std::array<int, 3>, int> ids;
  TestSurface s;
  s.implicit = F;
  auto id = [&](std::array<int, 3> g) {
    auto it = ids.find(g);
    if (it != ids.end()) return it->second;
    const Eigen::Vector3d c(2.0 * g[0] / n - 1.0, 2.0 * g[1] / n - 1.0, 2.0 * g[2] / n - 1.0);
    // Jitter on the unit sphere: a random offset of up to `jitter` cells, then normalise.
    const Eigen::Vector3d offset(U(rng), U(rng), U(rng));
    const Eigen::Vector3d onSphere = (c.normalized() + offset * (jitter * 2.0 / n / 1.3)).normalized();
    const int k = static_cast<int>(s.mesh.vertices.size());
    s.mesh.vertices.push_back(toSurface(onSphere));
    ids[g] = k;
    return k;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side <= 1; ++side)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          auto g = [&](int a, int b) {
            std::array<int, 3> p{};
            p[axis] = side * n;
            p[(axis + 1) % 3] = a;
            p[(axis + 2) % 3] = b;
            return p;
          };
          const int a = id(g(i, j)), b = id(g(i + 1, j)), c = id(g(i + 1, j + 1)), d = id(g(i, j + 1));
          s.mesh.triangles.push_back({a, b, c});
          s.mesh.triangles.push_back({a, c, d});
        }
  orientByImplicit(s.mesh, F);
  delaunayFlips(s.mesh);
  s.clean = s.mesh.vertices;
  return s;
}

inline TestSurface sphereSurface(double R, int n, double jitter = 0.4, unsigned seed = 1) {
  return cubeSphereSurface(
      n, jitter, seed, [R](const Eigen::Vector3d& u) { return Eigen::Vector3d(R * u); },
      [R](const Eigen::Vector3d& p) { return 0.5 * (p.squaredNorm() - R * R) / R; });
}

inline TestSurface ellipsoidSurface(double a, double b, double c, int n, double jitter = 0.4, unsigned seed = 2) {
  return cubeSphereSurface(
      n, jitter, seed, [=](const Eigen::Vector3d& u) { return Eigen::Vector3d(a * u.x(), b * u.y(), c * u.z()); },
      [=](const Eigen::Vector3d& p) {
        return 0.5 * (p.x() * p.x() / (a * a) + p.y() * p.y() / (b * b) + p.z() * p.z() / (c * c) - 1.0);
      });
}

// Radius r, axis z, z in [-h/2, h/2]; open ends are mesh boundaries.
inline TestSurface cylinderSurface(double r, double h, int nTheta, int nZ, double jitter = 0.4, unsigned seed = 3) {
  return parametricSurface([=](double t, double z) { return Eigen::Vector3d(r * std::cos(t), r * std::sin(t), z); },
                           [=](const Eigen::Vector3d& p) { return std::hypot(p.x(), p.y()) - r; }, 0, 2 * M_PI,
                           -h / 2, h / 2, nTheta, nZ, true, false, jitter, seed);
}

// Tube radius r around a circle of radius R in the xy plane.
inline TestSurface torusSurface(double R, double r, int nPhi, int nTheta, double jitter = 0.4, unsigned seed = 4) {
  return parametricSurface(
      [=](double phi, double th) {
        return Eigen::Vector3d((R + r * std::cos(th)) * std::cos(phi), (R + r * std::cos(th)) * std::sin(phi),
                               r * std::sin(th));
      },
      [=](const Eigen::Vector3d& p) {
        const double q = std::hypot(p.x(), p.y()) - R;
        return std::sqrt(q * q + p.z() * p.z()) - r;
      },
      0, 2 * M_PI, 0, 2 * M_PI, nPhi, nTheta, true, true, jitter, seed);
}

// Height field z = f(x, y) over a rectangle, normal up (+z).
inline TestSurface heightFieldSurface(const std::function<double(double, double)>& f, double x0, double x1, double y0,
                                      double y1, int nx, int ny, double jitter = 0.4, unsigned seed = 5) {
  return parametricSurface([=](double x, double y) { return Eigen::Vector3d(x, y, f(x, y)); },
                           [=](const Eigen::Vector3d& p) { return p.z() - f(p.x(), p.y()); }, x0, x1, y0, y1, nx, ny,
                           false, false, jitter, seed);
}

// The zero set of F sampled on a grid of cubes of edge `cell` (origin `lo`,
// F < 0 inside) as a marching-cubes mesh: one vertex per grid edge that F
// changes sign on, at the linear interpolation of F along it (Lorensen & Cline
// 1987), so the vertices are off the surface by the interpolation error and
// the triangles have the slivers and valences of an isosurface.  Instead of
// the 256-case table each cube's polygons are traced from its faces' segments
// (a face's 4 crossings, the ambiguous case, are paired by the sign of the
// face's centre value, which neighbouring cubes share, so the mesh is closed
// and manifold) and fanned into triangles.  The truth is evaluated at each
// vertex moved onto F = 0 by Newton steps along grad F.
inline TestSurface marchingCubesSurface(const Implicit& F, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                        double cell) {
  const int nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / cell)) + 1;
  const int ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / cell)) + 1;
  const int nz = static_cast<int>(std::ceil((hi.z() - lo.z()) / cell)) + 1;
  auto at = [&](int i, int j, int k) -> Eigen::Vector3d { return lo + cell * Eigen::Vector3d(i, j, k); };
  std::vector<double> value(static_cast<size_t>(nx) * ny * nz);
  auto vid = [&](int i, int j, int k) { return (static_cast<size_t>(k) * ny + j) * nx + i; };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double f = F(at(i, j, k));
        value[vid(i, j, k)] = f == 0.0 ? 1e-300 : f;  // no vertex on a grid point
      }
  TestSurface s;
  s.implicit = F;
  std::unordered_map<std::uint64_t, int> edgeVertex;  // grid edge (lower grid point, axis) -> vertex
  auto edgePoint = [&](const std::array<int, 3>& a, int axis) {
    const std::uint64_t key = static_cast<std::uint64_t>(vid(a[0], a[1], a[2])) * 3 + axis;
    auto it = edgeVertex.find(key);
    if (it != edgeVertex.end()) return it->second;
    std::array<int, 3> b = a;
    ++b[axis];
    const double fa = value[vid(a[0], a[1], a[2])], fb = value[vid(b[0], b[1], b[2])];
    const double t = fa / (fa - fb);
    const int id = static_cast<int>(s.mesh.vertices.size());
    s.mesh.vertices.push_back((1 - t) * at(a[0], a[1], a[2]) + t * at(b[0], b[1], b[2]));
    edgeVertex.emplace(key, id);
    return id;
  };
  // The 6 faces of a cube as (fixed axis, side); corners c0..c3 go around it.
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        bool neg = false, pos = false;
        for (int c = 0; c < 8; ++c) (value[vid(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2 & 1))] < 0 ? neg : pos) = true;
        if (!(neg && pos)) continue;
        std::vector<std::array<int, 2>> segments;
        for (int axis = 0; axis < 3; ++axis)
          for (int side = 0; side <= 1; ++side) {
            const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
            std::array<std::array<int, 3>, 4> corner;
            const int steps[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
            for (int c = 0; c < 4; ++c) {
              std::array<int, 3> g = {i, j, k};
              g[axis] += side;
              g[a1] += steps[c][0];
              g[a2] += steps[c][1];
              corner[c] = g;
            }
            double f[4];
            for (int c = 0; c < 4; ++c) f[c] = value[vid(corner[c][0], corner[c][1], corner[c][2])];
            int crossing[4], count = 0;  // crossing[e]: the point on edge e (corners e, e + 1), or -1
            for (int e = 0; e < 4; ++e) {
              crossing[e] = -1;
              if ((f[e] < 0) == (f[(e + 1) % 4] < 0)) continue;
              std::array<int, 3> base = corner[e];
              const std::array<int, 3>& other = corner[(e + 1) % 4];
              for (int d = 0; d < 3; ++d) base[d] = std::min(base[d], other[d]);
              crossing[e] = edgePoint(base, e % 2 == 0 ? a1 : a2);  // edges 0, 2 run along a1; 1, 3 along a2
              ++count;
            }
            if (count == 2) {
              int pair[2], m = 0;
              for (int e = 0; e < 4; ++e)
                if (crossing[e] >= 0) pair[m++] = crossing[e];
              segments.push_back({pair[0], pair[1]});
            } else if (count == 4) {  // corners 0 and 2 share a sign, 1 and 3 the other
              const double centre = 0.25 * (f[0] + f[1] + f[2] + f[3]);
              if ((centre < 0) == (f[0] < 0)) {  // 0 and 2 joined through the centre: cut off 1 and 3
                segments.push_back({crossing[0], crossing[1]});
                segments.push_back({crossing[2], crossing[3]});
              } else {  // cut off 0 and 2
                segments.push_back({crossing[3], crossing[0]});
                segments.push_back({crossing[1], crossing[2]});
              }
            }
          }
        // Chain the segments into loops (every point is on exactly two of them) and fan them.
        std::vector<bool> used(segments.size(), false);
        for (size_t first = 0; first < segments.size(); ++first) {
          if (used[first]) continue;
          used[first] = true;
          std::vector<int> loop = {segments[first][0], segments[first][1]};
          for (bool grown = true; grown;) {
            grown = false;
            for (size_t q = 0; q < segments.size(); ++q) {
              if (used[q]) continue;
              const int next = segments[q][0] == loop.back()   ? segments[q][1]
                               : segments[q][1] == loop.back() ? segments[q][0]
                                                               : -1;
              if (next < 0) continue;
              used[q] = true;
              grown = true;
              if (next != loop.front()) loop.push_back(next);
              break;
            }
          }
          for (size_t q = 1; q + 1 < loop.size(); ++q) s.mesh.triangles.push_back({loop[0], loop[q], loop[q + 1]});
        }
      }
  orientByImplicit(s.mesh, F);
  s.clean = s.mesh.vertices;
  for (Eigen::Vector3d& x : s.clean)
    for (int it = 0; it < 6; ++it) {
      const double h = 1e-5;
      Eigen::Vector3d g;
      for (int d = 0; d < 3; ++d) g[d] = (F(x + Eigen::Vector3d::Unit(d) * h) - F(x - Eigen::Vector3d::Unit(d) * h)) / (2 * h);
      x -= F(x) * g / g.squaredNorm();
    }
  return s;
}

// Marching-cubes meshes of the analytic surfaces (grid origin off every
// symmetry plane so no grid point is on the surface).
inline TestSurface marchingCubesTorus(double R, double r, double cell) {
  const double m = r + 2 * cell;
  return marchingCubesSurface(
      [=](const Eigen::Vector3d& p) {
        const double q = std::hypot(p.x(), p.y()) - R;
        return std::sqrt(q * q + p.z() * p.z()) - r;
      },
      Eigen::Vector3d(-R - m + 0.123 * cell, -R - m + 0.271 * cell, -m + 0.377 * cell), Eigen::Vector3d(R + m, R + m, m),
      cell);
}

inline TestSurface marchingCubesEllipsoid(double a, double b, double c, double cell) {
  return marchingCubesSurface(
      [=](const Eigen::Vector3d& p) {
        return 0.5 * (p.x() * p.x() / (a * a) + p.y() * p.y() / (b * b) + p.z() * p.z() / (c * c) - 1.0);
      },
      Eigen::Vector3d(-a - 2 * cell + 0.123 * cell, -b - 2 * cell + 0.271 * cell, -c - 2 * cell + 0.377 * cell),
      Eigen::Vector3d(a + 2 * cell, b + 2 * cell, c + 2 * cell), cell);
}

// Gaussian noise of standard deviation sigma along the analytic normal.
inline void addNormalNoise(TestSurface& s, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, sigma);
  for (size_t v = 0; v < s.mesh.vertices.size(); ++v) s.mesh.vertices[v] = s.clean[v] + N(rng) * s.truth(v).n;
}

inline double meanEdgeLength(const TriangleMesh& m) {
  double sum = 0;
  for (const auto& t : m.triangles)
    for (int c = 0; c < 3; ++c) sum += (m.vertices[t[c]] - m.vertices[t[(c + 1) % 3]]).norm();
  return sum / (3.0 * m.triangles.size());
}

}  // namespace bf::test
