// `brainforest contours` and `brainforest inspect` end to end: a synthetic
// NIfTI solid in, a validated stack out; bad inputs give one stderr line,
// exit 1 and no output file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_runner.h"
#include "contours/contour_stack_io.h"
#include "core/json.h"
#include "io/file_io.h"
#include "io/nifti_io.h"
#include "synthetic_volumes.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::runCli;
fs::path scratch(const std::string& name) { return test::scratchDir(name); }

TEST(ContourCli, ContoursOfASphereNiftiThenInspect) {
  const fs::path dir = scratch("contour_cli_sphere");
  const double R = 8;
  MaskVolume m = test::makeSphereMask(R, 0.5, Eigen::Vector3d(0.2, 0.1, -0.3));
  ASSERT_TRUE(io::writeMaskVolume((dir / "ball.nii.gz").string(), m).isOk());
  const fs::path stack = dir / "ball.json";
  CliRun r = runCli("contours --solid '" + (dir / "ball.nii.gz").string() + "' --spacing 1 --axis z --out '" + stack.string() + "'", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("[contours]"), std::string::npos);  // progress
  auto summary = parseJson(r.out);
  ASSERT_TRUE(summary.isOk()) << r.out;
  // Planes z = k mm cut a sphere of radius 8 in 15 to 17 sections, one contour each.
  const double sections = summary->find("sections")->asNumber();
  EXPECT_GE(sections, 15);
  EXPECT_LE(sections, 17);
  EXPECT_EQ(summary->find("contours")->asNumber(), sections);
  EXPECT_TRUE(summary->find("corrections")->isNumber());
  EXPECT_TRUE(summary->find("time_s")->isNumber());

  auto text = io::readTextFile(stack.string());
  ASSERT_TRUE(text.isOk());
  auto parsed = parseContourStack(*text);
  ASSERT_TRUE(parsed.isOk()) << parsed.message();
  EXPECT_EQ(parsed->name, "ball");
  EXPECT_EQ(parsed->frame.normal, Eigen::Vector3d::UnitZ());

  CliRun inspect = runCli("inspect '" + stack.string() + "'", dir);
  ASSERT_EQ(inspect.code, 0) << inspect.err;
  auto s = parseJson(inspect.out);
  ASSERT_TRUE(s.isOk()) << inspect.out;
  EXPECT_EQ(s->find("kind")->asString(), "contours");
  EXPECT_EQ(s->find("sections")->asNumber(), sections);
  EXPECT_EQ(s->find("max_nesting_depth")->asNumber(), 0);
  // The world bounding box is the sphere's, to within a voxel.
  const Json& bbox = *s->find("bbox");
  EXPECT_NEAR(bbox[0][0].asNumber(), 0.2 - R, 0.5);
  EXPECT_NEAR(bbox[1][1].asNumber(), 0.1 + R, 0.5);
}

TEST(ContourCli, InspectRejectsABadStackNamingFileSectionAndContour) {
  const fs::path dir = scratch("contour_cli_bad");
  const fs::path bad = dir / "pial.json";
  std::ofstream(bad) << R"({"format": "brainforest-contours", "version": 1, "units": "mm",
    "frame": {"origin": [0,0,0], "u": [1,0,0], "v": [0,1,0], "normal": [0,0,1]},
    "sections": [{"offset": 0, "contours": [[[0,0],[4,0],[4,4],[0,4]]]},
                 {"offset": 1, "contours": [[[0,0],[4,0],[4,4],[0,4]], [[10,0],[12,2],[12,0],[10,2]]]}]})";
  CliRun r = runCli("inspect '" + bad.string() + "'", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(r.err, "brainforest: " + bad.string() + ": section 1, contour 1: self-intersecting contour (edges 0 and 2 cross)\n");
  // Not JSON, unknown kind, missing file: one line each.
  std::ofstream(dir / "junk.json") << "{\"format\": ";
  r = runCli("inspect '" + (dir / "junk.json").string() + "'", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("junk.json: not JSON: line 1, column"), std::string::npos) << r.err;
  r = runCli("inspect '" + (dir / "missing.json").string() + "'", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;
}

TEST(ContourCli, ContoursRejectsBadInputWithoutWritingOutput) {
  const fs::path dir = scratch("contour_cli_errors");
  const fs::path out = dir / "out.json";
  MaskVolume empty({6, 6, 6}, Eigen::Matrix4d::Identity(), 0);
  ASSERT_TRUE(io::writeMaskVolume((dir / "empty.nii").string(), empty).isOk());
  std::ofstream(dir / "text.nii.gz") << "this is not a NIfTI file";
  MaskVolume ball = test::makeSphereMask(3, 0.5, Eigen::Vector3d::Zero());
  ASSERT_TRUE(io::writeMaskVolume((dir / "ball.nii").string(), ball).isOk());
  struct Case {
    std::string args, expect;
  } cases[] = {
      {"--solid '" + (dir / "nothing.nii.gz").string() + "'", "nothing.nii.gz"},
      {"--solid '" + (dir / "text.nii.gz").string() + "'", "text.nii.gz"},
      {"--solid '" + (dir / "empty.nii").string() + "'", "empty.nii: mask is empty (no nonzero voxel)"},
      {"--solid '" + (dir / "ball.nii").string() + "' --spacing -1", "--spacing must be > 0"},
      {"--solid '" + (dir / "ball.nii").string() + "' --axis w", "--axis must be x, y or z"},
      {"--solid '" + (dir / "ball.nii").string() + "' --smoothing abc", "--smoothing: 'abc' is not a number"},
  };
  for (const auto& c : cases) {
    CliRun r = runCli("contours " + c.args + " --out '" + out.string() + "'", dir);
    EXPECT_EQ(r.code, 1) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << " -> " << r.err;
    EXPECT_EQ(r.err.rfind("brainforest: ", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  CliRun help = runCli("contours --help", dir);
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("usage: brainforest contours"), std::string::npos);
}

}  // namespace
}  // namespace bf
