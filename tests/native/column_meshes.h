// Closed test surfaces for the BVH and column tests: a subdivided octahedron
// on a sphere, the same mesh jittered, and a folded "bumpy sphere"
// r(u) = R + A sin(k u_x) sin(k u_y) sin(k u_z) (u the unit direction) with its
// exact normals (gradient of the implicit F(x) = |x| - r(x / |x|) by central
// differences), from which an exact normal offset is built.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "surfaces/triangle_mesh.h"

namespace bf::test {

// Each triangle split into four `levels` times, the new vertices projected onto the unit sphere (the vertices
// must be on it); orientation kept.
inline void subdivideOnUnitSphere(TriangleMesh& m, int levels) {
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back((0.5 * (m.vertices[a] + m.vertices[b])).normalized());
      return mid[key] = static_cast<int>(m.vertices.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(4 * m.triangles.size());
    for (const auto& t : m.triangles) {
      const int a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), c = midpoint(t[2], t[0]);
      next.push_back({t[0], a, c});
      next.push_back({a, t[1], b});
      next.push_back({c, b, t[2]});
      next.push_back({a, b, c});
    }
    m.triangles = std::move(next);
  }
}

// An octahedron split `levels` times (each triangle into four), on the sphere of `radius`; outward oriented.
inline TriangleMesh octaSphere(int levels, double radius = 1) {
  TriangleMesh m;
  m.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  subdivideOnUnitSphere(m, levels);
  for (auto& v : m.vertices) v *= radius;
  return m;
}

// Icosphere: the icosahedron split `levels` times, on the sphere of radius `r` about `centre`, turned by
// `rotation` (so that two spheres' vertices do not line up).  Closed, oriented outward, every vertex exactly on
// the sphere.
inline TriangleMesh icosphere(double r, int levels, const Eigen::Vector3d& centre = Eigen::Vector3d::Zero(),
                              const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity()) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh m;
  m.vertices = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : m.vertices) p.normalize();
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9},  {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6},  {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  subdivideOnUnitSphere(m, levels);
  for (auto& p : m.vertices) p = centre + r * (rotation * p);
  return m;
}

// Every vertex moved by a uniform random vector of up to `amount` per coordinate.
inline TriangleMesh jittered(TriangleMesh m, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  for (auto& v : m.vertices) v += Eigen::Vector3d(u(rng), u(rng), u(rng));
  return m;
}

struct BumpySphere {
  double R = 20, A = 2, k = 6;
  double radius(const Eigen::Vector3d& u) const {
    return R + A * std::sin(k * u.x()) * std::sin(k * u.y()) * std::sin(k * u.z());
  }
  double implicit(const Eigen::Vector3d& x) const { return x.norm() - radius(x.normalized()); }
  Eigen::Vector3d normal(const Eigen::Vector3d& x) const {
    const double h = 1e-5;
    Eigen::Vector3d g;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(a) * h;
      g[a] = (implicit(x + e) - implicit(x - e)) / (2 * h);
    }
    return g.normalized();
  }
  // The octahedron sphere's directions pushed out to the bumpy radius.
  TriangleMesh mesh(int levels) const {
    TriangleMesh m = octaSphere(levels);
    for (auto& v : m.vertices) v = radius(v) * v;
    return m;
  }
  // The same connectivity moved by `d` along the exact normals.
  TriangleMesh offset(const TriangleMesh& m, double d) const {
    TriangleMesh o = m;
    for (auto& v : o.vertices) v += d * normal(v);
    return o;
  }
};

}  // namespace bf::test
