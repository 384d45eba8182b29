// Disk-shaped test surfaces for the macro-element tests: a quad grid of given
// points split into triangles, its border loop and corners, and three
// geometries with known maps to the unit square: a planar rectangle, a
// developable quarter cylinder, and a bumpy height-field disk.
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "surfaces/triangle_mesh.h"

namespace bf::test {

// A grid of (nx + 1) x (ny + 1) vertices, vertex (i, j) at index j (nx + 1) + i,
// each cell split along one diagonal (`flip(i, j)`: the diagonal (i+1, j)-(i, j+1)
// instead of (i, j)-(i+1, j+1)); triangles turn counter-clockwise in (i, j), so
// the normal is d/di x d/dj.  Border loop in that orientation: bottom row, right
// column, top row backwards, left column backwards.
struct GridDisk {
  int nx = 0, ny = 0;
  TriangleMesh mesh;
  int id(int i, int j) const { return j * (nx + 1) + i; }
  std::vector<int> borderLoop() const {
    std::vector<int> loop;
    for (int i = 0; i < nx; ++i) loop.push_back(id(i, 0));
    for (int j = 0; j < ny; ++j) loop.push_back(id(nx, j));
    for (int i = nx; i > 0; --i) loop.push_back(id(i, ny));
    for (int j = ny; j > 0; --j) loop.push_back(id(0, j));
    return loop;
  }
  std::array<int, 4> gridCorners() const { return {id(0, 0), id(nx, 0), id(nx, ny), id(0, ny)}; }
};

inline GridDisk gridDisk(int nx, int ny, const std::function<Eigen::Vector3d(int, int)>& point,
                         const std::function<bool(int, int)>& flip = nullptr) {
  GridDisk g;
  g.nx = nx, g.ny = ny;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) g.mesh.vertices.push_back(point(i, j));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = g.id(i, j), b = g.id(i + 1, j), c = g.id(i + 1, j + 1), d = g.id(i, j + 1);
      if (flip && flip(i, j)) {
        g.mesh.triangles.push_back({a, b, d});
        g.mesh.triangles.push_back({b, c, d});
      } else {
        g.mesh.triangles.push_back({a, b, c});
        g.mesh.triangles.push_back({a, c, d});
      }
    }
  return g;
}

// The planar rectangle [0, W] x [0, H] (z = 0): interior vertices moved by up to `jitter` cells in x and y, border
// vertices (not the corners) along their side; diagonals alternate.
inline GridDisk planarRectangle(int nx, int ny, double W, double H, double jitter, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  const double dx = W / nx, dy = H / ny;
  return gridDisk(
      nx, ny,
      [&](int i, int j) {
        const bool edgeX = i == 0 || i == nx, edgeY = j == 0 || j == ny;
        const double ex = u(rng), ey = u(rng);
        return Eigen::Vector3d(i * dx + (edgeX ? 0 : ex * dx), j * dy + (edgeY ? 0 : ey * dy), 0);
      },
      [](int i, int j) { return (i + j) % 2 == 1; });
}

// The quarter cylinder of radius R, angle theta in [0, pi/2], height z in [0, L]: columns at irregular angles
// theta_i, each vertex at its own height (jittered up to `jitter` rows, the bottom and top rows at 0 and L).
// Every triangle spans two neighbouring generator lines, whose strip is a plane, so the mesh is developable: it
// unrolls isometrically onto s_i (the sum of the chords 2 R sin(dtheta / 2) up to column i) by z.
struct QuarterCylinder {
  GridDisk grid;
  std::vector<double> s;  // unrolled abscissa per column, s[0] = 0
  std::vector<double> z;  // height per vertex
  double L = 0;
};
inline QuarterCylinder quarterCylinder(int nx, int ny, double R, double L, double jitter, unsigned seed) {
  QuarterCylinder q;
  q.L = L;
  std::vector<double> theta(nx + 1);
  for (int i = 0; i <= nx; ++i)
    theta[i] = M_PI / 2 * (static_cast<double>(i) / nx + 0.03 * std::sin(2 * M_PI * i / nx));
  theta[nx] = M_PI / 2;
  q.s.assign(nx + 1, 0.0);
  for (int i = 1; i <= nx; ++i) q.s[i] = q.s[i - 1] + 2 * R * std::sin((theta[i] - theta[i - 1]) / 2);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  q.z.resize((nx + 1) * (ny + 1));
  q.grid = gridDisk(
      nx, ny,
      [&](int i, int j) {
        const double z = j == 0 ? 0 : j == ny ? L : L * (j + u(rng)) / ny;
        q.z[j * (nx + 1) + i] = z;
        return Eigen::Vector3d(R * std::cos(theta[i]), R * std::sin(theta[i]), z);
      },
      [](int i, int j) { return (i * 7 + j * 3) % 5 < 2; });
  return q;
}

// A bumpy disk: the n x n grid on [-1, 1]^2 (interior vertices jittered up to `jitter` cells, random diagonals,
// but through the square's corner vertex in the four corner cells so that no interior edge joins two border
// vertices) mapped onto the unit disk by (x sqrt(1 - y^2 / 2), y sqrt(1 - x^2 / 2)), then lifted onto the height
// field z = 0.3 sin(3x) cos(2y) + 0.2 x y.  The triangles are irregular, those near the square's corners
// flattened most.
inline GridDisk bumpyDisk(int n, double jitter, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  std::bernoulli_distribution coin(0.5);
  const double h = 2.0 / n;
  std::vector<uint8_t> flips(n * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) flips[j * n + i] = coin(rng);
  // The corner cells: (0,0) and (n-1,n-1) need the diagonal (i,j)-(i+1,j+1), (n-1,0) and (0,n-1) the other.
  flips[0] = flips[n * n - 1] = 0;
  flips[n - 1] = flips[(n - 1) * n] = 1;
  return gridDisk(
      n, n,
      [&](int i, int j) {
        const bool border = i == 0 || i == n || j == 0 || j == n;
        double x = -1 + i * h, y = -1 + j * h;
        if (!border) x += u(rng) * h, y += u(rng) * h;
        const double px = x * std::sqrt(1 - y * y / 2), py = y * std::sqrt(1 - x * x / 2);
        return Eigen::Vector3d(px, py, 0.3 * std::sin(3 * px) * std::cos(2 * py) + 0.2 * px * py);
      },
      [&](int i, int j) { return flips[j * n + i] == 1; });
}

}  // namespace bf::test
