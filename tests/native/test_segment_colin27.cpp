// `brainforest segment` on Colin27 (Debian's mricron-data) with a purely
// cortical parcellation: AAL's table without its cerebellar labels (codes
// 9xxx), as many users' atlases are.  Truth: AAL's own cerebellar labels,
// which the run does not see.  The pial solid must leave the cerebellum out
// (the image separates it: infratentorial_separation), the report must say
// the image decided and warn.  With AAL whole the solid holds 0.9 ml of
// AAL's cerebellum (the labels' own registration); cortical-only, before the
// image separation, it took in 33.6 ml.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "cli_runner.h"
#include "core/json.h"
#include "io/file_io.h"
#include "io/nifti_io.h"
#include "volume/label_table.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

constexpr const char* kT1 = "/usr/share/mricron/templates/ch2better.nii.gz";
constexpr const char* kAtlas = "/usr/share/mricron/templates/aal.nii.gz";
constexpr const char* kTable = "/usr/share/mricron/templates/aal.nii.txt";

TEST(Colin27Segmentation, ACorticalOnlyAtlasLeavesTheCerebellumOutByTheImage) {
  ASSERT_TRUE(fs::exists(kT1) && fs::exists(kAtlas) && fs::exists(kTable)) << "mricron-data is not installed";
  const fs::path dir = test::scratchDir("segment_cortical_atlas");
  auto tableText = io::readTextFile(kTable);
  ASSERT_TRUE(tableText) << tableText.message();
  auto table = parseLabelTable(*tableText);
  ASSERT_TRUE(table) << table.message();
  // The table without its cerebellar rows (the atlas volume is AAL's: its cerebellar voxels become unknown).
  std::istringstream lines(*tableText);
  std::string line, cortical;
  while (std::getline(lines, line)) {
    std::istringstream f(line);
    int index = 0, code = 0;
    std::string name;
    if (f >> index >> name >> code && code / 1000 == 9) continue;
    cortical += line + "\n";
  }
  ASSERT_TRUE(io::writeFileAtomic((dir / "cortical.txt").string(), cortical));
  const auto run = test::runCli("segment --quiet --atlas-table '" + (dir / "cortical.txt").string() +
                                    "' --out '" + (dir / "seg").string() + "'",
                                dir);
  ASSERT_EQ(run.code, 0) << run.err;
  auto report = parseJson(test::slurp(dir / "seg" / "segment.json"));
  ASSERT_TRUE(report) << report.message();
  const Json* infra = report->find("infratentorial");
  ASSERT_TRUE(infra && infra->find("method"));
  EXPECT_EQ(infra->find("method")->asString(), "image");
  EXPECT_TRUE(infra->find("warning") && !infra->find("warning")->asString().empty());
  EXPECT_TRUE(report->find("pial")->find("is_ball")->asBool());
  EXPECT_TRUE(report->find("white")->find("is_ball")->asBool());

  // AAL's cerebellum inside the pial solid: each pial voxel's centre looked up in the atlas (nearest voxel).
  auto pial = io::readMaskVolume((dir / "seg" / "pial.nii.gz").string());
  auto atlas = io::readLabelVolume(kAtlas);
  ASSERT_TRUE(pial && atlas);
  const Eigen::Matrix4d toAtlas = atlas->voxelToWorld.inverse() * pial->voxelToWorld;
  const double voxelMl = std::abs(pial->voxelToWorld.block<3, 3>(0, 0).determinant()) / 1000.0;
  int64_t inside = 0, cerebellar = 0;
  for (int k = 0; k < pial->dims[2]; ++k)
    for (int j = 0; j < pial->dims[1]; ++j)
      for (int i = 0; i < pial->dims[0]; ++i) {
        if (!pial->at(i, j, k)) continue;
        ++inside;
        const Eigen::Vector4d a = toAtlas * Eigen::Vector4d(i, j, k, 1);
        const int ai = static_cast<int>(std::lround(a[0])), aj = static_cast<int>(std::lround(a[1])),
                  ak = static_cast<int>(std::lround(a[2]));
        if (ai < 0 || aj < 0 || ak < 0 || ai >= atlas->dims[0] || aj >= atlas->dims[1] ||
            ak >= atlas->dims[2])
          continue;
        const AtlasLabel* l = table->find(atlas->at(ai, aj, ak));
        cerebellar += l && l->code / 1000 == 9;
      }
  std::printf("cortical-only atlas: pial solid %.1f ml, of it AAL's cerebellum %.2f ml; seeds %s\n",
              inside * voxelMl, cerebellar * voxelMl, infra->dump().c_str());
  EXPECT_LT(cerebellar * voxelMl, 5.0);
  // The cerebrum stays: AAL whole gives 717 ml (the cerebellar leak removed, the midbrain is the difference).
  EXPECT_GT(inside * voxelMl, 700.0);

  // Same input, one thread instead of the cores: the same bytes in every file (the segmentation grows and
  // measures on threads; its timings are in the stdout summary, not in the files).
  const auto again = test::runCli("segment --quiet --atlas-table '" + (dir / "cortical.txt").string() + "' --out '" +
                                      (dir / "seg1").string() + "'",
                                  dir, "BRAINFOREST_THREADS=1 ");
  ASSERT_EQ(again.code, 0) << again.err;
  for (const char* f : {"white.nii.gz", "pial.nii.gz", "ribbon.nii.gz"})
    EXPECT_TRUE(test::slurp(dir / "seg" / f) == test::slurp(dir / "seg1" / f)) << f;
  // segment.json names its outputs: the second run's folder is another.
  std::string second = test::slurp(dir / "seg1" / "segment.json");
  const std::string from = (dir / "seg1").string() + "/", to = (dir / "seg").string() + "/";
  for (size_t at; (at = second.find(from)) != std::string::npos;) second.replace(at, from.size(), to);
  EXPECT_TRUE(test::slurp(dir / "seg" / "segment.json") == second);
}

}  // namespace
}  // namespace bf
