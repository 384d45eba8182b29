// makeWellComposed: critical configurations gone, topology (components,
// cavities, tunnels) unchanged, constraints respected.  Well-composedness is
// checked independently of the repair's own counter: 6- and 26-connected
// components of the object and of the background must agree (Latecki 1995:
// they do in a well-composed set), counted by a plain flood fill here.
#include <gtest/gtest.h>

#include <queue>
#include <random>

#include "synthetic_volumes.h"
#include "volume/digital_topology.h"
#include "volume/topology_preserving_growth.h"
#include "volume/well_composed_repair.h"

namespace bf {
namespace {

// Components of the voxels equal to `value` under 6- or 26-adjacency
// (the grid is padded by one background layer for value 0).
int components(const MaskVolume& m, uint8_t value, bool six) {
  const int nx = m.dims[0] + 2, ny = m.dims[1] + 2, nz = m.dims[2] + 2;
  auto get = [&](int x, int y, int z) {
    const int i = x - 1, j = y - 1, k = z - 1;
    return m.inside(i, j, k) ? m.at(i, j, k) : uint8_t(0);
  };
  std::vector<char> seen(static_cast<size_t>(nx) * ny * nz, 0);
  auto id = [&](int x, int y, int z) { return static_cast<size_t>(x) + static_cast<size_t>(nx) * (y + static_cast<size_t>(ny) * z); };
  int n = 0;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        if (get(x, y, z) != value || seen[id(x, y, z)]) continue;
        ++n;
        std::queue<std::array<int, 3>> q;
        q.push({x, y, z});
        seen[id(x, y, z)] = 1;
        while (!q.empty()) {
          auto [a, b, c] = q.front();
          q.pop();
          for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) {
                const int order = std::abs(dx) + std::abs(dy) + std::abs(dz);
                if (order == 0 || (six && order > 1)) continue;
                const int u = a + dx, v = b + dy, w = c + dz;
                if (u < 0 || v < 0 || w < 0 || u >= nx || v >= ny || w >= nz) continue;
                if (get(u, v, w) != value || seen[id(u, v, w)]) continue;
                seen[id(u, v, w)] = 1;
                q.push({u, v, w});
              }
        }
      }
  return n;
}

void expectRepaired(MaskVolume m, const char* name) {
  const VolumeTopology before = topologyOf(m);
  const int64_t criticalBefore = countCriticalConfigurations(m);
  auto r = makeWellComposed(m);
  ASSERT_TRUE(r.isOk()) << r.message();
  const VolumeTopology after = topologyOf(m);
  std::printf("[%s] critical %lld -> %lld, added %lld, removed %lld, passes %d; components %d, cavities %d, tunnels %lld\n",
              name, static_cast<long long>(criticalBefore), static_cast<long long>(r->remaining),
              static_cast<long long>(r->added), static_cast<long long>(r->removed), r->passes, after.components,
              after.cavities, static_cast<long long>(after.tunnels));
  EXPECT_EQ(r->remaining, 0);
  EXPECT_EQ(countCriticalConfigurations(m), 0);
  EXPECT_EQ(after.components, before.components);
  EXPECT_EQ(after.cavities, before.cavities);
  EXPECT_EQ(after.tunnels, before.tunnels);
  EXPECT_EQ(components(m, 1, true), components(m, 1, false));
  EXPECT_EQ(components(m, 0, true), components(m, 0, false));
}

MaskVolume empty(int n) { return MaskVolume({n, n, n}, Eigen::Matrix4d::Identity(), 0); }

void box(MaskVolume& m, int x0, int y0, int z0, int x1, int y1, int z1) {
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) m.at(x, y, z) = 1;
}

TEST(WellComposed, CountsKnownConfigurations) {
  MaskVolume m = empty(12);
  box(m, 2, 2, 2, 4, 4, 4);
  EXPECT_EQ(countCriticalConfigurations(m), 0);  // a box is well-composed
  MaskVolume edge = m;
  box(edge, 5, 5, 2, 7, 7, 4);  // touches the first box along the 3-voxel edge x=4.5, y=4.5
  EXPECT_EQ(countCriticalConfigurations(edge), 3);
  MaskVolume corner = m;
  box(corner, 5, 5, 5, 7, 7, 7);  // touches it at one vertex
  EXPECT_EQ(countCriticalConfigurations(corner), 1);
}

TEST(WellComposed, EdgeAndVertexContactsKeepTopology) {
  MaskVolume m = empty(14);
  box(m, 2, 2, 2, 4, 4, 4);
  box(m, 5, 5, 2, 7, 7, 4);    // edge contact
  box(m, 8, 8, 5, 10, 10, 7);  // vertex contact with the second box
  expectRepaired(m, "boxes");
}

TEST(WellComposed, NoisyBallsFromTheGrowth) {
  // As in the segmentation: thresholded noise near the boundary of a sphere
  // and of a torus, then topology-preserving growth from one voxel (a ball
  // in (26, 6) topology with many edge and vertex contacts).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(0.0, 1.0);
  for (int shape = 0; shape < 2; ++shape) {
    const MaskVolume m = shape == 0 ? test::makeSphereMask(9.0, 1.0, Eigen::Vector3d::Zero())
                                    : test::makeTorusMask(8.0, 3.0, 1.0, Eigen::Vector3d::Zero(),
                                                          Eigen::Vector3d(0.3, 0.2, 1.0).normalized());
    MaskVolume noisy = m;
    for (int k = 1; k + 1 < m.dims[2]; ++k)
      for (int j = 1; j + 1 < m.dims[1]; ++j)
        for (int i = 1; i + 1 < m.dims[0]; ++i) {
          int around = 0;
          for (int d = -1; d <= 1; d += 2) around += m.at(i + d, j, k) + m.at(i, j + d, k) + m.at(i, j, k + d);
          if (around > 0 && around < 6 && jitter(rng) < 0.35) noisy.at(i, j, k) ^= 1;
        }
    std::vector<uint16_t> priority(noisy.size());
    for (auto& p : priority) p = static_cast<uint16_t>(jitter(rng) * 1000);
    MaskVolume ball = noisy.like<uint8_t>(0);
    for (size_t s = 0; s < noisy.size(); ++s)
      if (noisy.data[s] && m.data[s]) {
        // Seed at a voxel deep inside: all 26 neighbours in the solid.
        const int i = static_cast<int>(s % m.dims[0]), j = static_cast<int>(s / m.dims[0] % m.dims[1]),
                  k = static_cast<int>(s / m.dims[0] / m.dims[1]);
        if (neighbourhoodOf(noisy, i, j, k) == (1u << 27) - 1) {
          ball.data[s] = 1;
          break;
        }
      }
    ASSERT_TRUE(growPreservingTopology(ball, noisy, priority).isOk());
    ASSERT_TRUE(topologyOf(ball).isBall());
    ASSERT_GT(countCriticalConfigurations(ball), 20);
    expectRepaired(ball, shape == 0 ? "noisy sphere ball" : "noisy torus ball");
  }
}

TEST(WellComposed, RespectsConstraints) {
  MaskVolume m = empty(12);
  box(m, 2, 2, 2, 4, 4, 4);
  box(m, 5, 5, 2, 7, 7, 4);
  const MaskVolume keep = m;              // nothing may leave
  MaskVolume mayAdd = empty(12);          // nothing may join
  auto r = makeWellComposed(m, {&mayAdd, &keep});
  ASSERT_TRUE(r.isOk());
  EXPECT_EQ(r->added + r->removed, 0);
  EXPECT_EQ(r->remaining, 3);  // reported, not hidden
  MaskVolume wrong = empty(5);
  EXPECT_FALSE(makeWellComposed(m, {&wrong, nullptr}).isOk());
}

}  // namespace
}  // namespace bf
