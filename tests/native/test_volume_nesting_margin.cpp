// Nesting margin: where a white solid touches the pial solid's boundary it is
// pulled back by exactly the touching layer, known from the shapes, and stays
// a ball; what cannot go without changing its topology is reported.
#include <gtest/gtest.h>

#include <cmath>

#include "synthetic_volumes.h"
#include "volume/digital_topology.h"
#include "volume/nesting_margin.h"
#include "volume/well_composed_repair.h"

namespace bf {
namespace {

constexpr double kVoxel = 0.5;

// Both voxelized on the same grid: `inner` and `outer` shapes over one box.
struct Pair {
  MaskVolume inner, outer;
};

Pair voxelizePair(const test::Shape& inner, const test::Shape& outer, double half) {
  const Eigen::Vector3d lo = Eigen::Vector3d::Constant(-half), hi = Eigen::Vector3d::Constant(half);
  return {test::voxelize(inner, lo, hi, kVoxel), test::voxelize(outer, lo, hi, kVoxel)};
}

bool subsetOf(const MaskVolume& a, const MaskVolume& b) {
  for (size_t s = 0; s < a.size(); ++s)
    if (a.data[s] && !b.data[s]) return false;
  return true;
}

// Independent of the carving's own test: every white voxel's six face
// neighbours are pial.
int64_t marginBreaks(const MaskVolume& inner, const MaskVolume& outer) {
  int64_t n = 0;
  const int off[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int k = 0; k < inner.dims[2]; ++k)
    for (int j = 0; j < inner.dims[1]; ++j)
      for (int i = 0; i < inner.dims[0]; ++i) {
        if (!inner.at(i, j, k)) continue;
        bool ok = outer.at(i, j, k);
        for (const auto& o : off) {
          const int x = i + o[0], y = j + o[1], z = k + o[2];
          ok = ok && outer.inside(x, y, z) && outer.at(x, y, z);
        }
        n += ok ? 0 : 1;
      }
  return n;
}

// A hemisphere-like pair: a white ball of 7 mm and a pial ball of 10 mm, both
// cut by the plane x = 6 mm (the medial cut), so that they share the disc of
// the cut where the white reaches it.  Only the white layer next to the cut
// touches the pial boundary (elsewhere the two are 3 mm apart), so the
// carving must remove exactly the white voxels whose centres lie within one
// voxel of the plane, x > 6 - h.
TEST(NestingMargin, SharedCutFaceLosesExactlyItsLayer) {
  const double cut = 6.0 + 0.1;  // off the voxel centres, so that the layer is well defined
  auto white = [=](const Eigen::Vector3d& p) { return p.norm() <= 7.0 && p.x() <= cut; };
  auto pial = [=](const Eigen::Vector3d& p) { return p.norm() <= 10.0 && p.x() <= cut; };
  Pair pair = voxelizePair(white, pial, 11);
  ASSERT_TRUE(topologyOf(pair.inner).isBall());
  int64_t layer = 0, rest = 0;
  for (int k = 0; k < pair.inner.dims[2]; ++k)
    for (int j = 0; j < pair.inner.dims[1]; ++j)
      for (int i = 0; i < pair.inner.dims[0]; ++i) {
        if (!pair.inner.at(i, j, k)) continue;
        (pair.inner.worldOf(i, j, k).x() > cut - kVoxel ? layer : rest) += 1;
      }
  ASSERT_GT(layer, 100);  // the shared disc, radius ~3.5 mm: ~160 voxels of 0.5 mm
  ASSERT_GT(marginBreaks(pair.inner, pair.outer), 0);

  auto stats = carveNestingMargin(pair.inner, pair.outer);
  ASSERT_TRUE(stats.isOk()) << stats.message();
  EXPECT_EQ(stats->touching, layer);
  EXPECT_EQ(stats->removed, layer);
  EXPECT_EQ(stats->left, 0);
  int64_t after = 0;
  for (auto b : pair.inner.data) after += b;
  EXPECT_EQ(after, rest);
  EXPECT_EQ(marginBreaks(pair.inner, pair.outer), 0);
  EXPECT_EQ(*countNestingMarginViolations(pair.inner, pair.outer), 0);
  EXPECT_TRUE(topologyOf(pair.inner).isBall());
  EXPECT_TRUE(subsetOf(pair.inner, pair.outer));
}

// An internally tangent pair (white ball of 6 mm centred 2 mm off the pial
// ball of 8 mm: they touch at one point) on an oblique grid; after the
// carving and the well-composed repair restricted to the margin's interior,
// as the segmentation runs them, the margin holds and the white is a
// well-composed ball that lost only voxels near the contact point.
TEST(NestingMargin, TangentContactOnAnObliqueGridThenWellComposed) {
  const Eigen::Vector3d c(2.0, 0.03, -0.02), contact = c + Eigen::Vector3d(6, 0, 0);
  const Eigen::Vector3d lo = Eigen::Vector3d::Constant(-9), hi = Eigen::Vector3d::Constant(9);
  const Eigen::Matrix3d rot = test::obliqueRotation();
  MaskVolume white = test::voxelize(test::sphereShape(c, 6.0), lo, hi, kVoxel, rot);
  MaskVolume pial = test::voxelize(test::sphereShape(Eigen::Vector3d::Zero(), 8.0), lo, hi, kVoxel, rot);
  const MaskVolume before = white;
  ASSERT_GT(marginBreaks(white, pial), 0);
  auto stats = carveNestingMargin(white, pial);
  ASSERT_TRUE(stats.isOk()) << stats.message();
  EXPECT_EQ(stats->left, 0);
  // What went is what has a face neighbour beyond the pial sphere (centre
  // farther than 8 mm - one voxel from its centre), and that is only near the
  // contact: the spheres' gap 8 - |c + 6u| stays under a voxel for angles up
  // to 47 degrees from it, a chord of 4.8 mm.
  double farthest = 0;
  int64_t removed = 0;
  for (int k = 0; k < white.dims[2]; ++k)
    for (int j = 0; j < white.dims[1]; ++j)
      for (int i = 0; i < white.dims[0]; ++i)
        if (before.at(i, j, k) && !white.at(i, j, k)) {
          ++removed;
          const Eigen::Vector3d p = white.worldOf(i, j, k);
          EXPECT_GT(p.norm(), 8.0 - kVoxel) << "removed far from the pial boundary at " << p.transpose();
          farthest = std::max(farthest, (p - contact).norm());
        }
  EXPECT_EQ(removed, stats->removed);
  EXPECT_GT(removed, 0);
  EXPECT_LT(farthest, 5.5);
  const MaskVolume interior = nestingMarginInterior(pial);
  auto composed = makeWellComposed(white, {&interior, nullptr});
  ASSERT_TRUE(composed.isOk());
  EXPECT_EQ(composed->remaining, 0);
  EXPECT_EQ(marginBreaks(white, pial), 0);
  EXPECT_TRUE(topologyOf(white).isBall());
}

// A white plate that is the whole pial solid (no grey at all): every voxel
// breaks the margin and the carving peels it by simple points; what is left
// is still one ball and is reported, not hidden.
TEST(NestingMargin, NoGreyAtAllLeavesANonSimpleRemainderAndSaysSo) {
  auto plate = [](const Eigen::Vector3d& p) {
    return std::abs(p.x()) <= 3.0 && std::abs(p.y()) <= 3.0 && std::abs(p.z()) <= 0.3;
  };
  Pair pair = voxelizePair(plate, plate, 4);
  auto stats = carveNestingMargin(pair.inner, pair.outer);
  ASSERT_TRUE(stats.isOk());
  EXPECT_GT(stats->removed, 0);
  EXPECT_GT(stats->left, 0);
  EXPECT_EQ(*countNestingMarginViolations(pair.inner, pair.outer), stats->left);
  EXPECT_TRUE(topologyOf(pair.inner).isBall());

  MaskVolume other = test::makeSphereMask(2, kVoxel, Eigen::Vector3d::Zero());
  EXPECT_FALSE(carveNestingMargin(other, pair.outer).isOk());
  EXPECT_FALSE(countNestingMarginViolations(other, pair.outer).isOk());
}

}  // namespace
}  // namespace bf
