// Hemisphere segmentation on a synthetic brain with known anatomy: two
// ellipsoidal hemispheres (white core, 4 mm grey shell), a ventricle, a deep
// grey nucleus, a sulcus bridged by a grey handle, and a cerebellum, with an
// atlas on a coarser grid.  The answers (which voxels belong to which solid,
// the shell thickness, the topology) are known by construction.
#include <gtest/gtest.h>

#include <random>

#include "volume/digital_topology.h"
#include "volume/hemisphere_segmentation.h"
#include "volume/label_table.h"

namespace bf {
namespace {

constexpr double kGreyThickness = 4.0;

struct SyntheticBrain {
  ScalarVolume t1;
  LabelVolume atlas;
  LabelTable table;
  Eigen::Vector3d ventricle{18, 0, 2}, caudate{14, 6, 4};
};

double ellipsoidLevel(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Vector3d& axes) {
  return ((p - c).array() / axes.array()).matrix().norm();
}

SyntheticBrain makeBrain() {
  SyntheticBrain b;
  const double h = 0.5;
  Eigen::Matrix4d affine = Eigen::Matrix4d::Identity();
  affine.diagonal().head<3>().setConstant(h);
  affine.block<3, 1>(0, 3) = Eigen::Vector3d(-42, -30, -42);
  b.t1 = ScalarVolume({169, 121, 145}, affine, 0.0f);
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0, 3);
  const Eigen::Vector3d outer(18, 26, 20);
  for (int k = 0; k < b.t1.dims[2]; ++k)
    for (int j = 0; j < b.t1.dims[1]; ++j)
      for (int i = 0; i < b.t1.dims[0]; ++i) {
        Eigen::Vector3d p = b.t1.worldOf(i, j, k);
        float v = 0;
        for (double side : {-1.0, 1.0}) {
          Eigen::Vector3d c(side * 20, 0, 0);
          double lvl = ellipsoidLevel(p, c, outer);
          double white = ellipsoidLevel(p, c, outer - Eigen::Vector3d::Constant(kGreyThickness));
          if (white <= 1) v = 112;
          else if (lvl <= 1) v = 85;
        }
        // Cerebellum below the hemispheres.
        if ((p - Eigen::Vector3d(0, -8, -30)).norm() <= 11) v = (p - Eigen::Vector3d(0, -8, -30)).norm() <= 7 ? 112 : 85;
        // Ventricle and deep grey nucleus inside the right white matter.
        if ((p - b.ventricle).norm() <= 3) v = 0;
        if ((p - b.caudate).norm() <= 2.5) v = 85;
        // A sulcus on the right hemisphere's top, with a 1.5 mm grey floor above
        // the white matter (as real sulcal fundi have) and a grey bridge across it.
        const Eigen::Vector3d floor = outer - Eigen::Vector3d::Constant(kGreyThickness - 1.5);
        if (p.x() > 8 && std::abs(p.y()) < 0.8 && p.z() > 0 && v == 85 &&
            ellipsoidLevel(p, Eigen::Vector3d(20, 0, 0), floor) > 1)
          v = 0;
        if (p.x() > 8 && std::abs(p.y()) < 1.0 && std::hypot(p.x() - 20, p.z() - 18.75) < 0.6 && v == 0 &&
            ellipsoidLevel(p, Eigen::Vector3d(20, 0, 0), outer) < 0.99)
          v = 85;
        b.t1.at(i, j, k) = v > 0 ? std::max(1.0f, v + noise(rng)) : 0.0f;
      }
  // Atlas on a 2 mm grid: cortex labels on the grey shells, cerebellum, caudate.
  Eigen::Matrix4d a2 = Eigen::Matrix4d::Identity();
  a2.diagonal().head<3>().setConstant(2.0);
  a2.block<3, 1>(0, 3) = Eigen::Vector3d(-44, -32, -44);
  b.atlas = LabelVolume({45, 33, 45}, a2, 0);
  for (int k = 0; k < b.atlas.dims[2]; ++k)
    for (int j = 0; j < b.atlas.dims[1]; ++j)
      for (int i = 0; i < b.atlas.dims[0]; ++i) {
        Eigen::Vector3d p = b.atlas.worldOf(i, j, k);
        int32_t l = 0;
        for (double side : {-1.0, 1.0}) {
          double lvl = ellipsoidLevel(p, Eigen::Vector3d(side * 20, 0, 0), outer);
          if (lvl <= 1 && lvl > 0.8) l = side < 0 ? 1 : (p.y() < -10 ? 3 : 2);
        }
        if ((p - Eigen::Vector3d(0, -8, -30)).norm() <= 11) l = p.x() < 0 ? 91 : 92;
        if ((p - b.caudate).norm() <= 2.5) l = 72;
        b.atlas.at(i, j, k) = l;
      }
  b.table = *parseLabelTable(
      "1 Frontal_L 2001\r\n2 Frontal_R 2002\r\n3 Temporal_R 8202\r\n72 Caudate_R 7002\r\n91 Cerebelum_L 9001\r\n"
      "92 Cerebelum_R 9002\r\n");
  return b;
}

bool insideAt(const MaskVolume& m, const Eigen::Vector3d& world) {
  Eigen::Vector3d v = m.voxelOf(world);
  int i = std::lround(v.x()), j = std::lround(v.y()), k = std::lround(v.z());
  return m.inside(i, j, k) && m.at(i, j, k);
}

TEST(HemisphereSegmentation, SyntheticBrainGivesBallsWithTheKnownAnatomy) {
  SyntheticBrain b = makeBrain();
  SegmentationOptions options;
  options.hemisphere = Hemisphere::Right;
  auto seg = segmentHemisphere(b.t1, b.atlas, b.table, options);
  ASSERT_TRUE(seg.isOk()) << seg.message();
  const Json& r = seg->report;

  // Topology: balls, checked independently; the naive threshold has the handle.
  EXPECT_TRUE(topologyOf(seg->white).isBall());
  EXPECT_TRUE(topologyOf(seg->pial).isBall());
  EXPECT_TRUE(r.find("pial")->find("is_ball")->asBool());
  EXPECT_GE(r.find("pial")->find("naive_threshold")->find("genus")->asNumber(), 1);

  // Thresholds between the tissue means (85 grey, 112 white).
  double gw = r.find("thresholds")->find("grey_white")->asNumber();
  EXPECT_GT(gw, 92);
  EXPECT_LT(gw, 105);

  // Ventricle and deep grey nucleus filled into the white solid; grey shell
  // in the ribbon; other hemisphere and cerebellum excluded.
  EXPECT_TRUE(insideAt(seg->white, b.ventricle));
  EXPECT_TRUE(insideAt(seg->white, b.caudate));
  EXPECT_TRUE(insideAt(seg->ribbon, Eigen::Vector3d(20, 0, -18.5)));  // bottom of the grey shell
  EXPECT_TRUE(insideAt(seg->white, Eigen::Vector3d(20, 10, 0)));
  int64_t leftVoxels = 0, cerebellumVoxels = 0;
  for (int k = 0; k < seg->pial.dims[2]; ++k)
    for (int j = 0; j < seg->pial.dims[1]; ++j)
      for (int i = 0; i < seg->pial.dims[0]; ++i) {
        if (!seg->pial.at(i, j, k)) continue;
        Eigen::Vector3d p = seg->pial.worldOf(i, j, k);
        leftVoxels += p.x() < 0;
        cerebellumVoxels += (p - Eigen::Vector3d(0, -8, -30)).norm() <= 10;
      }
  EXPECT_EQ(leftVoxels, 0);
  EXPECT_EQ(cerebellumVoxels, 0);

  // The sulcus stays open: its floor is not in the pial solid.
  EXPECT_FALSE(insideAt(seg->pial, Eigen::Vector3d(14, 0, 18)));

  // Thickness of the 3 mm shell (voxel estimate, 0.5 mm voxels).
  double thickness = r.find("thickness")->find("median_mm")->asNumber();
  EXPECT_NEAR(thickness, kGreyThickness, 0.5);

  // Ribbon volume per lobe: both cortical lobes present.
  const Json* lobes = r.find("ribbon")->find("by_lobe");
  ASSERT_NE(lobes->find("frontal"), nullptr);
  ASSERT_NE(lobes->find("temporal"), nullptr);
  EXPECT_GT(lobes->find("frontal")->find("volume_ml")->asNumber(), 1.0);
}

TEST(HemisphereSegmentation, LeftHemisphereMirrorsTheRight) {
  SyntheticBrain b = makeBrain();
  SegmentationOptions options;
  options.hemisphere = Hemisphere::Left;
  auto seg = segmentHemisphere(b.t1, b.atlas, b.table, options);
  ASSERT_TRUE(seg.isOk()) << seg.message();
  EXPECT_TRUE(topologyOf(seg->pial).isBall());
  EXPECT_TRUE(insideAt(seg->white, Eigen::Vector3d(-20, 0, 0)));
  EXPECT_FALSE(insideAt(seg->pial, Eigen::Vector3d(20, 0, 0)));
}

TEST(HemisphereSegmentation, RejectsInputsItCannotSegment) {
  SyntheticBrain b = makeBrain();
  ScalarVolume head = b.t1;
  for (float& v : head.data) v += 5;  // no zero background: not brain-extracted
  auto r = segmentHemisphere(head, b.atlas, b.table, {});
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("not brain-extracted"), std::string::npos) << r.message();

  ScalarVolume empty = b.t1.like<float>(0.0f);
  r = segmentHemisphere(empty, b.atlas, b.table, {});
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("no voxel above zero"), std::string::npos);

  LabelVolume far = b.atlas;
  far.voxelToWorld(0, 3) += 1000;  // atlas somewhere else
  r = segmentHemisphere(b.t1, far, b.table, {});
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("does not overlap"), std::string::npos) << r.message();

  ScalarVolume flat = b.t1;
  for (float& v : flat.data) v = v > 0 ? 90.0f : 0.0f;  // no contrast
  r = segmentHemisphere(flat, b.atlas, b.table, {});
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("contrast"), std::string::npos) << r.message();
}

}  // namespace
}  // namespace bf
