// Digital topology against known answers: the simple-point predicate against
// an independent coordinate-based implementation of its definition, and the
// invariants (components, cavities, genus) of solids whose topology is known.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "synthetic_volumes.h"
#include "volume/digital_topology.h"

namespace bf {
namespace {

// Reference: the Bertrand–Malandain conditions evaluated with explicit
// coordinates and breadth-first search (no bit tricks shared with the code).
bool referenceSimple(Neighbourhood n) {
  struct P { int x, y, z; };
  auto inObject = [&](int x, int y, int z) { return (n >> ((z + 1) * 9 + (y + 1) * 3 + (x + 1))) & 1u; };
  auto count = [&](bool object, int adjacency, bool needFace) {
    std::vector<P> cells;
    for (int z = -1; z <= 1; ++z)
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) {
          if (x == 0 && y == 0 && z == 0) continue;
          int m = std::abs(x) + std::abs(y) + std::abs(z);
          if (!object && m == 3) continue;  // background restricted to N18
          if (static_cast<bool>(inObject(x, y, z)) == object) cells.push_back({x, y, z});
        }
    std::vector<int> comp(cells.size(), -1);
    int components = 0;
    for (size_t s = 0; s < cells.size(); ++s) {
      if (comp[s] >= 0) continue;
      std::vector<size_t> queue{s};
      comp[s] = components;
      bool touchesFace = false;
      for (size_t q = 0; q < queue.size(); ++q) {
        const P& a = cells[queue[q]];
        if (std::abs(a.x) + std::abs(a.y) + std::abs(a.z) == 1) touchesFace = true;
        for (size_t t = 0; t < cells.size(); ++t) {
          if (comp[t] >= 0) continue;
          const P& b = cells[t];
          int dx = std::abs(a.x - b.x), dy = std::abs(a.y - b.y), dz = std::abs(a.z - b.z);
          bool adjacent = adjacency == 26 ? std::max({dx, dy, dz}) == 1 : dx + dy + dz == 1;
          if (adjacent) {
            comp[t] = components;
            queue.push_back(t);
          }
        }
      }
      if (!needFace || touchesFace) ++components;
    }
    return components;
  };
  return count(true, 26, false) == 1 && count(false, 6, true) == 1;
}

TEST(DigitalTopology, SimplePointMatchesReferenceOnRandomNeighbourhoods) {
  std::mt19937 rng(7);
  int simple = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    // Vary the density so that both answers are common.
    std::bernoulli_distribution bit(0.15 + 0.7 * (trial % 10) / 9.0);
    Neighbourhood n = 0;
    for (int b = 0; b < 27; ++b)
      if (b != 13 && bit(rng)) n |= 1u << b;
    bool expected = referenceSimple(n);
    simple += expected;
    ASSERT_EQ(isSimplePoint(n), expected) << "neighbourhood " << n;
  }
  EXPECT_GT(simple, 2000);
  EXPECT_LT(simple, 18000);
}

TEST(DigitalTopology, SimplePointKnownConfigurations) {
  auto bit = [](int x, int y, int z) { return 1u << ((z + 1) * 9 + (y + 1) * 3 + (x + 1)); };
  EXPECT_FALSE(isSimplePoint(0));                                   // isolated: would add a component
  EXPECT_TRUE(isSimplePoint(bit(-1, 0, 0)));                        // end of a line
  EXPECT_FALSE(isSimplePoint(bit(-1, 0, 0) | bit(1, 0, 0)));        // joins two pieces
  Neighbourhood ring = 0;                                           // planar ring around the centre
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x)
      if (x || y) ring |= bit(x, y, 0);
  EXPECT_FALSE(isSimplePoint(ring));                                // would close a tunnel
  Neighbourhood full = 0;
  for (int b = 0; b < 27; ++b)
    if (b != 13) full |= 1u << b;
  EXPECT_FALSE(isSimplePoint(full));                                // would fill a cavity
  Neighbourhood half = 0;                                           // a flat face below
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) half |= bit(x, y, -1);
  EXPECT_TRUE(isSimplePoint(half));
}

TEST(DigitalTopology, InvariantsOfKnownSolids) {
  const Eigen::Vector3d c(0.3, -0.2, 0.1);
  VolumeTopology sphere = topologyOf(test::makeSphereMask(6, 0.5, c));
  EXPECT_EQ(sphere.components, 1);
  EXPECT_EQ(sphere.cavities, 0);
  EXPECT_EQ(sphere.tunnels, 0);
  EXPECT_TRUE(sphere.isBall());

  VolumeTopology torus = topologyOf(test::makeTorusMask(6, 2, 0.5, c, Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(torus.components, 1);
  EXPECT_EQ(torus.cavities, 0);
  EXPECT_EQ(torus.tunnels, 1);
  EXPECT_EQ(torus.euler, 0);

  VolumeTopology hollow = topologyOf(test::makeHollowSphereMask(4, 7, 0.5, c));
  EXPECT_EQ(hollow.components, 1);
  EXPECT_EQ(hollow.cavities, 1);
  EXPECT_EQ(hollow.tunnels, 0);
  EXPECT_EQ(hollow.euler, 2);

  VolumeTopology tunnel = topologyOf(test::makeTunnelCubeMask(5, 2, 0.5, c));
  EXPECT_EQ(tunnel.components, 1);
  EXPECT_EQ(tunnel.tunnels, 1);

  // Double torus: two tori overlapping along x.
  auto t1 = test::torusShape(Eigen::Vector3d(-5, 0, 0), Eigen::Vector3d::UnitZ(), 4, 1.5);
  auto t2 = test::torusShape(Eigen::Vector3d(5, 0, 0), Eigen::Vector3d::UnitZ(), 4, 1.5);
  MaskVolume dbl = test::voxelize([&](const Eigen::Vector3d& p) { return t1(p) || t2(p); },
                                  Eigen::Vector3d(-11, -6, -2.5), Eigen::Vector3d(11, 6, 2.5), 0.4);
  VolumeTopology two = topologyOf(dbl);
  EXPECT_EQ(two.components, 1);
  EXPECT_EQ(two.tunnels, 2);

  // Two separate balls, and two balls that overlap into one.
  auto a = test::sphereShape(Eigen::Vector3d(-4, 0, 0), 3), b = test::sphereShape(Eigen::Vector3d(4, 0, 0), 3);
  MaskVolume apart = test::voxelize([&](const Eigen::Vector3d& p) { return a(p) || b(p); }, Eigen::Vector3d(-8, -4, -4),
                                    Eigen::Vector3d(8, 4, 4), 0.5);
  EXPECT_EQ(topologyOf(apart).components, 2);
  auto b2 = test::sphereShape(Eigen::Vector3d(1.5, 0, 0), 3);
  MaskVolume merged = test::voxelize([&](const Eigen::Vector3d& p) { return a(p) || b2(p); }, Eigen::Vector3d(-8, -4, -4),
                                     Eigen::Vector3d(8, 4, 4), 0.5);
  EXPECT_TRUE(topologyOf(merged).isBall());
}

}  // namespace
}  // namespace bf
