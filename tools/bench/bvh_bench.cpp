// Speed of TriangleBvh (shared/surfaces/triangle_bvh.h) on a 524,288-triangle jittered sphere, moved here
// from tests/native/test_triangle_bvh.cpp (it printed the times and asserted nothing of them; the tests
// there check the tree against CGAL): build, 200k closestPoint, 200k firstHit, 20k inside, wall seconds
// on one thread (on a shared machine the wall time also counts waiting for a core).
//
// Usage: build/native/tools/bench/bvh_bench   (cmake --build build/native --target bvh_bench)
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "column_meshes.h"
#include "surfaces/triangle_bvh.h"

using namespace bf;

int main() {
  const TriangleMesh m = test::jittered(test::octaSphere(8, 50), 0.01, 5);
  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  const TriangleBvh bvh(m);
  auto t1 = Clock::now();
  std::mt19937 rng(4);
  std::vector<Eigen::Vector3d> near(200000);
  for (auto& p : near) p = m.vertices[rng() % m.vertices.size()] * (1 + 0.05 * (rng() % 1000) / 1000.0 - 0.025);
  double sum = 0;
  for (const auto& p : near) sum += bvh.closestPoint(p).distance;
  auto t2 = Clock::now();
  int hits = 0;
  for (const auto& p : near) hits += bvh.firstHit(p, p * 1.01).triangle >= 0;
  auto t3 = Clock::now();
  int in = 0;
  for (int i = 0; i < 20000; ++i) in += bvh.inside(near[i]);
  auto t4 = Clock::now();
  auto s = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  std::printf("bvh %zu triangles: build %.3f s; 200k closestPoint %.3f s (mean distance %.4g); 200k firstHit %.3f s "
              "(%d hits); 20k inside %.3f s (%d in)\n",
              m.triangles.size(), s(t0, t1), s(t1, t2), sum / near.size(), s(t2, t3), hits, s(t3, t4), in);
  return 0;
}
