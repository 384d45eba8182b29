// The main job on the real default data (Colin27 + AAL from Debian's
// mricron-data): `brainforest build` must give topological balls, a cortical
// thickness in the physiological range and the thesis's section count.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_runner.h"
#include "contours/contour_stack_io.h"
#include "core/json.h"
#include "io/file_io.h"
#include "io/nifti_io.h"
#include "volume/digital_topology.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

TEST(BuildColin27, RightHemisphereSolidsAndContours) {
  if (!fs::exists("/usr/share/mricron/templates/ch2better.nii.gz"))
    GTEST_SKIP() << "mricron-data is not installed (tools/install_deps.sh installs it)";
  const fs::path dir = test::scratchDir("build_colin27");
  test::CliRun r = test::runCli("build --quiet --out '" + (dir / "out").string() + "'", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  auto text = io::readTextFile((dir / "out" / "report.json").string());
  ASSERT_TRUE(text.isOk());
  auto report = parseJson(*text);
  ASSERT_TRUE(report.isOk()) << report.message();
  const Json& seg = *report->find("segment");

  // Topology, recomputed here from the written solids.
  for (const char* solid : {"white", "pial"}) {
    auto mask = io::readMaskVolume((dir / "out" / "segment" / (std::string(solid) + ".nii.gz")).string());
    ASSERT_TRUE(mask.isOk()) << mask.message();
    VolumeTopology t = topologyOf(*mask);
    EXPECT_EQ(t.components, 1) << solid;
    EXPECT_EQ(t.cavities, 0) << solid;
    EXPECT_EQ(t.tunnels, 0) << solid;
  }
  // The naive threshold really is defective (the reason for the construction).
  EXPECT_GT(seg.find("pial")->find("naive_threshold")->find("genus")->asNumber(), 20);

  const double thickness = seg.find("thickness")->find("median_mm")->asNumber();
  EXPECT_GE(thickness, 2.0);
  EXPECT_LE(thickness, 4.0);
  const Json* lobes = seg.find("ribbon")->find("by_lobe");
  for (const char* lobe : {"frontal", "insula", "limbic", "occipital", "parietal", "temporal"})
    EXPECT_GT(lobes->find(lobe)->find("volume_ml")->asNumber(), 5.0) << lobe;

  // About 256 coronal sections at 0.7 mm (the hemisphere spans y = -104 .. 74.5 mm).
  for (const char* name : {"pial", "white"}) {
    auto stackText = io::readTextFile((dir / "out" / "contours" / (std::string(name) + ".json")).string());
    ASSERT_TRUE(stackText.isOk());
    auto stack = parseContourStack(*stackText);
    ASSERT_TRUE(stack.isOk()) << stack.message();
    EXPECT_EQ(stack->name, name);
    EXPECT_NEAR(static_cast<double>(stack->sections.size()), 250, 12) << name;
  }
  auto pial = parseContourStack(*io::readTextFile((dir / "out" / "contours" / "pial.json").string()));
  EXPECT_NEAR(static_cast<double>(pial->sections.size()), 256, 3);
}

}  // namespace
}  // namespace bf
