// Volume-stage building blocks against known answers: the exact distance
// transform against brute force, the Gaussian mixture against known
// parameters, nearest-neighbour label resampling, slice-wise holes, the
// geodesic Voronoi partition, and label-table parsing errors.
#include <gtest/gtest.h>

#include <random>

#include "synthetic_volumes.h"
#include "volume/distance_transform.h"
#include "volume/geodesic_voronoi.h"
#include "volume/label_table.h"
#include "volume/resample_labels.h"
#include "volume/slice_hole_fill.h"
#include "volume/tissue_mixture.h"
#include "volume/ventricle_fill.h"

namespace bf {
namespace {

TEST(DistanceTransform, MatchesBruteForceOnAnisotropicGrid) {
  Eigen::Matrix4d affine = Eigen::Matrix4d::Identity();
  affine.diagonal().head<3>() = Eigen::Vector3d(0.5, 0.8, 1.3);
  MaskVolume m({17, 13, 11}, affine, 0);
  std::mt19937 rng(1);
  std::bernoulli_distribution on(0.03);
  std::vector<Eigen::Vector3d> sites;
  for (int k = 0; k < 11; ++k)
    for (int j = 0; j < 13; ++j)
      for (int i = 0; i < 17; ++i)
        if (on(rng)) {
          m.at(i, j, k) = 1;
          sites.push_back(m.worldOf(i, j, k));
        }
  ASSERT_GT(sites.size(), 10u);
  Volume<float> d = squaredDistanceTo(m, 1);
  for (int k = 0; k < 11; ++k)
    for (int j = 0; j < 13; ++j)
      for (int i = 0; i < 17; ++i) {
        double best = 1e30;
        for (const auto& s : sites) best = std::min(best, (m.worldOf(i, j, k) - s).squaredNorm());
        ASSERT_NEAR(d.at(i, j, k), best, 1e-4 * (1 + best)) << i << "," << j << "," << k;
      }
  MaskVolume none = m.like<uint8_t>(0);
  EXPECT_TRUE(std::isinf(squaredDistanceTo(none, 1).data[0]));
}

TEST(TissueMixture, RecoversKnownGaussians) {
  std::mt19937 rng(5);
  std::normal_distribution<float> grey(85, 8), white(113, 3.5);
  std::vector<float> s;
  for (int n = 0; n < 70000; ++n) s.push_back(grey(rng));
  for (int n = 0; n < 30000; ++n) s.push_back(white(rng));
  auto m = fitTissueMixture(s, 2);
  ASSERT_TRUE(m.isOk());
  EXPECT_NEAR(m->classes[0].mean, 85, 0.5);
  EXPECT_NEAR(m->classes[1].mean, 113, 0.3);
  EXPECT_NEAR(m->classes[0].sigma, 8, 0.4);
  EXPECT_NEAR(m->classes[1].sigma, 3.5, 0.3);
  EXPECT_NEAR(m->classes[0].weight, 0.7, 0.02);
  // Bayes boundary: where 0.7 N(85, 8) = 0.3 N(113, 3.5), found independently by scanning.
  double best = 0, bestGap = 1e9;
  for (double x = 90; x < 112; x += 1e-3) {
    double a = 0.7 / 8 * std::exp(-0.5 * std::pow((x - 85) / 8, 2));
    double b = 0.3 / 3.5 * std::exp(-0.5 * std::pow((x - 113) / 3.5, 2));
    if (std::abs(std::log(a / b)) < bestGap) { bestGap = std::abs(std::log(a / b)); best = x; }
  }
  EXPECT_NEAR(m->boundary(0, 1), best, 0.5);
  EXPECT_FALSE(fitTissueMixture(std::vector<float>(100, 3.0f), 2).isOk());
  EXPECT_FALSE(fitTissueMixture(std::vector<float>(5, 3.0f), 2).isOk());
}

TEST(ResampleLabels, NearestNeighbourInWorldMillimetresWithShift) {
  Eigen::Matrix4d coarse = Eigen::Matrix4d::Identity();  // 1 mm, origin 0
  LabelVolume labels({10, 10, 10}, coarse, 0);
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) labels.at(i, j, k) = 1 + i + 10 * j + 100 * k;
  Eigen::Matrix4d fine = Eigen::Matrix4d::Identity();
  fine.diagonal().head<3>().setConstant(0.5);
  fine.block<3, 1>(0, 3) = Eigen::Vector3d(0.1, 0.1, 0.1);
  LabelVolume out = resampleLabelsNearest(labels, fine, {20, 20, 20}, Eigen::Vector3d::Zero());
  // Fine voxel (5, 2, 7) is at world (2.6, 1.1, 3.6): nearest coarse voxel (3, 1, 4).
  EXPECT_EQ(out.at(5, 2, 7), 1 + 3 + 10 * 1 + 100 * 4);
  LabelVolume shifted = resampleLabelsNearest(labels, fine, {20, 20, 20}, Eigen::Vector3d(1.0, 0, 0));
  EXPECT_EQ(shifted.at(5, 2, 7), 1 + 4 + 10 * 1 + 100 * 4);
  EXPECT_EQ(out.at(18, 18, 18), 1 + 9 + 90 + 900);  // 9.1 mm -> voxel 9
  EXPECT_EQ(out.at(19, 19, 19), 0);                 // 9.6 mm rounds to voxel 10: outside the atlas
  LabelVolume outside = resampleLabelsNearest(labels, fine, {20, 20, 20}, Eigen::Vector3d(20, 0, 0));
  EXPECT_EQ(outside.at(5, 2, 7), 0);
}

TEST(SliceHoles, FillsEnclosedCavitiesButNotOpenNotches) {
  // A hollow sphere is a hole in every orientation; a notch open to the
  // outside (a "sulcus") is a hole in none.
  MaskVolume hollow = test::makeHollowSphereMask(3, 6, 0.5, Eigen::Vector3d::Zero());
  MaskVolume holes = sliceHoles(hollow, 2);
  Eigen::Vector3d c = hollow.voxelOf(Eigen::Vector3d::Zero());
  EXPECT_EQ(holes.at(std::lround(c.x()), std::lround(c.y()), std::lround(c.z())), 1);
  int64_t filled = 0;
  for (auto v : holes.data) filled += v;
  EXPECT_NEAR(filled * 0.125, 4.0 / 3 * 3.14159265 * 27, 0.15 * 4.0 / 3 * 3.14159265 * 27);
  MaskVolume notch = test::voxelize(
      [](const Eigen::Vector3d& p) { return p.norm() <= 6 && !(std::abs(p.y()) < 1 && p.z() > 0); },
      Eigen::Vector3d::Constant(-7), Eigen::Vector3d::Constant(7), 0.5);
  MaskVolume none = sliceHoles(notch, 2);
  for (auto v : none.data) ASSERT_EQ(v, 0);
}

TEST(GeodesicVoronoi, LabelsFollowPathsInsideTheDomain) {
  // A U-shaped domain: seed A at one leg's tip, seed B at the other's; a
  // voxel next to A's leg across the gap belongs to B's side geodesically.
  MaskVolume domain({21, 11, 1}, Eigen::Matrix4d::Identity(), 0);
  for (int i = 0; i < 21; ++i) domain.at(i, 0, 0) = 1;                 // the bottom of the U
  for (int j = 0; j < 11; ++j) domain.at(0, j, 0) = domain.at(20, j, 0) = 1;
  LabelVolume seeds = domain.like<int32_t>(0);
  seeds.at(0, 10, 0) = 7;
  seeds.at(20, 10, 0) = 9;
  VoronoiPartition v = geodesicVoronoi(seeds, domain);
  EXPECT_EQ(v.label.at(0, 3, 0), 7);
  EXPECT_EQ(v.label.at(20, 3, 0), 9);
  EXPECT_EQ(v.label.at(4, 0, 0), 7);
  EXPECT_EQ(v.label.at(16, 0, 0), 9);
  EXPECT_EQ(v.steps.at(10, 0, 0), 20);
  EXPECT_EQ(v.label.at(5, 5, 0), 0);  // outside the domain
}

TEST(VentricleFill, FluidLinedByWhiteIsKeptFluidLinedByCortexIsNot) {
  // A block: left half white, right half grey (cortex, 4 mm thick above the
  // white floor).  A "ventricle" cavity in the white with a 0.5 mm partial-
  // volume rim that reads as grey, and a "sulcus" slit cut into the grey.
  Eigen::Matrix4d a = Eigen::Matrix4d::Identity();
  a.diagonal().head<3>().setConstant(0.5);
  MaskVolume white({60, 30, 30}, a, 0), tissue({60, 30, 30}, a, 1), pockets({60, 30, 30}, a, 0);
  for (int k = 0; k < 30; ++k)
    for (int j = 0; j < 30; ++j)
      for (int i = 0; i < 60; ++i) {
        Eigen::Vector3d p = white.worldOf(i, j, k);
        bool isWhite = p.x() < 15;
        double dv = (p - Eigen::Vector3d(7, 7, 7)).norm();
        bool ventricle = dv < 3, rim = dv >= 3 && dv < 3.5;
        bool sulcus = p.x() > 22 && p.x() < 23 && p.z() > 3;
        if (ventricle || sulcus) {
          tissue.at(i, j, k) = 0;
          pockets.at(i, j, k) = 1;
        }
        white.at(i, j, k) = isWhite && !ventricle && !rim ? 1 : 0;
      }
  MaskVolume v = ventriclesNearestToWhite(pockets, white, tissue);
  Eigen::Vector3d vc = v.voxelOf(Eigen::Vector3d(7, 7, 7)), sc = v.voxelOf(Eigen::Vector3d(22.5, 7, 10));
  EXPECT_EQ(v.at(std::lround(vc.x()), std::lround(vc.y()), std::lround(vc.z())), 1);
  EXPECT_EQ(v.at(std::lround(sc.x()), std::lround(sc.y()), std::lround(sc.z())), 0);
  int64_t kept = 0, ventricleVoxels = 0;
  for (size_t s = 0; s < v.size(); ++s) kept += v.data[s];
  for (int k = 0; k < 30; ++k)
    for (int j = 0; j < 30; ++j)
      for (int i = 0; i < 60; ++i) ventricleVoxels += (v.worldOf(i, j, k) - Eigen::Vector3d(7, 7, 7)).norm() < 3;
  EXPECT_EQ(kept, ventricleVoxels);  // the whole cavity, nothing of the sulcus
}

TEST(LabelTable, ParsesAalLinesAndNamesBadLines) {
  auto t = parseLabelTable("1 Precentral_L 2001\r\n86 Temporal_Mid_R 8202\n\n");
  ASSERT_TRUE(t.isOk()) << t.message();
  EXPECT_EQ(t->labels.size(), 2u);
  EXPECT_EQ(t->find(86)->name, "Temporal_Mid_R");
  EXPECT_EQ(t->find(86)->code, 8202);
  EXPECT_EQ(std::string(lobeGroupName(t->find(86)->code / 1000)), "temporal");
  auto missing = parseLabelTable("1 Precentral_L 2001\n2 Precentral_R\n");
  ASSERT_FALSE(missing.isOk());
  EXPECT_EQ(missing.message(), "line 2: expected 'index name code'");
  auto extra = parseLabelTable("1 A 2001 x\n");
  EXPECT_EQ(extra.message(), "line 1: unexpected text 'x'");
  auto repeated = parseLabelTable("1 A 2001\n1 B 2002\n");
  EXPECT_EQ(repeated.message(), "line 2: label index 1 repeated");
  auto zero = parseLabelTable("0 A 2001\n");
  EXPECT_EQ(zero.message(), "line 1: label index must be positive");
  EXPECT_EQ(parseLabelTable("\n").message(), "no labels in table");
}

}  // namespace
}  // namespace bf
