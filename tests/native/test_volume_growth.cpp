// Topology-preserving growth: whatever the candidate set's topology, the
// grown solid is a ball; what it leaves out is a thin cut, not a chunk.
#include <gtest/gtest.h>

#include "synthetic_volumes.h"
#include "volume/digital_topology.h"
#include "volume/distance_transform.h"
#include "volume/topology_preserving_growth.h"

namespace bf {
namespace {

struct Grown {
  MaskVolume solid;
  GrowthStats stats;
};

// Grow from the deepest candidate voxel with the given priority (or all equal).
Grown growFromDeepest(const MaskVolume& candidates, std::vector<uint16_t> priority = {}) {
  if (priority.empty()) priority.assign(candidates.size(), 0);
  Volume<float> depth = squaredDistanceTo(candidates, 0);
  size_t seed = 0;
  for (size_t s = 0; s < depth.size(); ++s)
    if (candidates.data[s] && depth.data[s] > depth.data[seed]) seed = s;
  Grown g{candidates.like<uint8_t>(0), {}};
  g.solid.data[seed] = 1;
  auto stats = growPreservingTopology(g.solid, candidates, priority);
  EXPECT_TRUE(stats.isOk()) << stats.message();
  g.stats = *stats;
  return g;
}

int64_t count(const MaskVolume& m) {
  int64_t n = 0;
  for (auto b : m.data) n += b;
  return n;
}

TEST(TopologyPreservingGrowth, BallCandidatesAreFilledCompletely) {
  MaskVolume ball = test::makeSphereMask(6, 0.5, Eigen::Vector3d(0.1, 0.2, 0.3));
  Grown g = growFromDeepest(ball);
  EXPECT_EQ(g.stats.rejected, 0);
  EXPECT_EQ(count(g.solid), count(ball));
  EXPECT_TRUE(topologyOf(g.solid).isBall());
}

TEST(TopologyPreservingGrowth, AdversarialOrderDoesNotOpenATunnel) {
  // Priority makes the growth run around an equatorial ring of the ball
  // first: closing the ring early would make a handle; the result must still
  // be the whole ball, a ball.
  MaskVolume ball = test::makeSphereMask(6, 0.5, Eigen::Vector3d::Zero());
  std::vector<uint16_t> priority(ball.size(), 10);
  for (int k = 0; k < ball.dims[2]; ++k)
    for (int j = 0; j < ball.dims[1]; ++j)
      for (int i = 0; i < ball.dims[0]; ++i) {
        Eigen::Vector3d p = ball.worldOf(i, j, k);
        double rho = std::hypot(p.x(), p.y());
        if (std::abs(p.z()) < 1 && rho > 4) priority[ball.index(i, j, k)] = 0;
      }
  MaskVolume seed = ball.like<uint8_t>(0);
  Eigen::Vector3d sv = ball.voxelOf(Eigen::Vector3d(5, 0, 0));
  seed.at(std::lround(sv.x()), std::lround(sv.y()), std::lround(sv.z())) = 1;
  auto stats = growPreservingTopology(seed, ball, priority);
  ASSERT_TRUE(stats.isOk());
  EXPECT_EQ(stats->rejected, 0);
  EXPECT_TRUE(topologyOf(seed).isBall());
}

TEST(TopologyPreservingGrowth, TorusIsCutIntoABallByAThinSlab) {
  const double R = 8, r = 3, h = 0.5;
  MaskVolume torus = test::makeTorusMask(R, r, h, Eigen::Vector3d(0.2, 0.1, 0), Eigen::Vector3d::UnitZ());
  ASSERT_EQ(topologyOf(torus).tunnels, 1);
  Grown g = growFromDeepest(torus);
  VolumeTopology t = topologyOf(g.solid);
  EXPECT_TRUE(t.isBall());
  // The cut is a thin slab across the tube: at most ~2 voxel layers of its cross-section.
  const double crossSection = 3.14159265 * r * r / (h * h);
  EXPECT_GT(g.stats.rejected, 0);
  EXPECT_LT(g.stats.rejected, 2.5 * crossSection);
}

TEST(TopologyPreservingGrowth, HollowShellKeepsItsInsideConnectedToTheOutside) {
  MaskVolume shell = test::makeHollowSphereMask(4, 7, 0.5, Eigen::Vector3d::Zero());
  Grown g = growFromDeepest(shell);
  VolumeTopology t = topologyOf(g.solid);
  EXPECT_TRUE(t.isBall());            // no cavity: a channel is left open
  EXPECT_GT(g.stats.rejected, 0);
  EXPECT_LT(g.stats.rejected, 60);    // the channel is a few voxels, not a hole in the shell
}

TEST(TopologyPreservingGrowth, TunnelCubeAndDoubleTorusBecomeBalls) {
  MaskVolume cube = test::makeTunnelCubeMask(5, 2, 0.5, Eigen::Vector3d::Zero());
  Grown g = growFromDeepest(cube);
  EXPECT_TRUE(topologyOf(g.solid).isBall());
  EXPECT_GT(count(g.solid), 0.9 * count(cube));

  auto t1 = test::torusShape(Eigen::Vector3d(-5, 0, 0), Eigen::Vector3d::UnitZ(), 4, 1.5);
  auto t2 = test::torusShape(Eigen::Vector3d(5, 0, 0), Eigen::Vector3d::UnitZ(), 4, 1.5);
  MaskVolume dbl = test::voxelize([&](const Eigen::Vector3d& p) { return t1(p) || t2(p); },
                                  Eigen::Vector3d(-11, -6, -2.5), Eigen::Vector3d(11, 6, 2.5), 0.4);
  Grown d = growFromDeepest(dbl);
  EXPECT_TRUE(topologyOf(d.solid).isBall());
  EXPECT_GT(count(d.solid), 0.9 * count(dbl));
}

TEST(TopologyPreservingGrowth, ReachesATouchingBlobThroughTheContact) {
  auto a = test::sphereShape(Eigen::Vector3d(-3, 0, 0), 3), b = test::sphereShape(Eigen::Vector3d(2.6, 0, 0), 3);
  MaskVolume blobs = test::voxelize([&](const Eigen::Vector3d& p) { return a(p) || b(p); }, Eigen::Vector3d(-7, -4, -4),
                                    Eigen::Vector3d(7, 4, 4), 0.5);
  ASSERT_EQ(topologyOf(blobs).components, 1);
  Grown g = growFromDeepest(blobs);
  EXPECT_EQ(count(g.solid), count(blobs));
  EXPECT_TRUE(topologyOf(g.solid).isBall());
}

TEST(TopologyPreservingGrowth, RejectsMismatchedSizes) {
  MaskVolume a = test::makeSphereMask(3, 0.5, Eigen::Vector3d::Zero());
  std::vector<uint16_t> priority(3, 0);
  auto r = growPreservingTopology(a, a, priority);
  EXPECT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("differ in size"), std::string::npos);
}

}  // namespace
}  // namespace bf
