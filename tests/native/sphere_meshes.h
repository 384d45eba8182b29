// An icosphere for tests that need a closed, oriented sphere mesh whose every
// vertex lies exactly on the sphere (nesting, repair).
#pragma once

#include <array>
#include <cmath>
#include <map>
#include <vector>

#include <Eigen/Geometry>

#include "surfaces/triangle_mesh.h"

namespace bf {

// Icosphere: the icosahedron, each triangle split in four `levels` times,
// vertices projected onto the sphere of radius `r` about `centre` and turned
// by `rotation` (so that two spheres' vertices do not line up).  Closed,
// oriented outward, every vertex exactly on the sphere.
inline TriangleMesh icosphere(double r, int levels, const Eigen::Vector3d& centre = Eigen::Vector3d::Zero(),
                       const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity()) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    f.swap(next);
  }
  TriangleMesh m;
  for (const auto& p : v) m.vertices.push_back(centre + r * (rotation * p));
  m.triangles = f;
  return m;
}

}  // namespace bf
