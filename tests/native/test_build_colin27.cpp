// The main job on the real default data (Colin27 + AAL from Debian's
// mricron-data): `brainforest build` must give topological balls, a cortical
// thickness in the physiological range, the thesis's section count, and
// both surfaces written, closed and enclosing the solid they were cut from.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include <Eigen/Geometry>

#include "cli_runner.h"
#include "colin27_anatomy_checks.h"
#include "colin27_macro_checks.h"
#include "contours/contour_stack_io.h"
#include "core/json.h"
#include "io/file_io.h"
#include "io/nifti_io.h"
#include "io/ply_io.h"
#include "volume/digital_topology.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

TEST(BuildColin27, RightHemisphereSolidsAndContours) {
  if (!fs::exists("/usr/share/mricron/templates/ch2better.nii.gz"))
    GTEST_SKIP() << "mricron-data is not installed (tools/install_deps.sh installs it)";
  const fs::path dir = test::scratchDir("build_colin27");
  // An earlier run's model, which this run must replace or remove (never leave looking current).
  fs::create_directories(dir / "out" / "model");
  for (const char* f : {"model.json", "model.glb"}) {
    std::FILE* stale = std::fopen((dir / "out" / "model" / f).c_str(), "w");
    ASSERT_NE(stale, nullptr);
    std::fputs("stale\n", stale);
    std::fclose(stale);
  }
  // And an earlier run's demo population (a drawer tree: index.json and a drawer).
  fs::create_directories(dir / "out" / "neurons" / "Frontal");
  for (const char* f : {"index.json", "Frontal/fe-000001.swc"}) {
    std::FILE* stale = std::fopen((dir / "out" / "neurons" / f).c_str(), "w");
    ASSERT_NE(stale, nullptr);
    std::fputs("stale\n", stale);
    std::fclose(stale);
  }
  test::CliRun r = test::runCli("build --quiet --out '" + (dir / "out").string() + "'", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  auto text = io::readTextFile((dir / "out" / "report.json").string());
  ASSERT_TRUE(text.isOk());
  auto report = parseJson(*text);
  ASSERT_TRUE(report.isOk()) << report.message();
  const Json& seg = *report->find("segment");

  // Topology, recomputed here from the written solids.
  std::map<std::string, VolumeTopology> digital;
  for (const char* solid : {"white", "pial"}) {
    auto mask = io::readMaskVolume((dir / "out" / "segment" / (std::string(solid) + ".nii.gz")).string());
    ASSERT_TRUE(mask.isOk()) << mask.message();
    VolumeTopology t = topologyOf(*mask);
    EXPECT_EQ(t.components, 1) << solid;
    EXPECT_EQ(t.cavities, 0) << solid;
    EXPECT_EQ(t.tunnels, 0) << solid;
    digital[solid] = t;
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

  // Surfaces: every guarantee met, so written (PLY and glb); recounted here
  // from the file: every edge in exactly two triangles, used once each way;
  // enclosed volume against the solid's voxel count (independent of the
  // reconstruction; the two differ by the sections' sampling, < 1 %).
  const Json* surfaces = report->find("surfaces");
  ASSERT_NE(surfaces, nullptr);
  for (const char* name : {"pial", "white"}) {
    const Json* s = surfaces->find(name);
    ASSERT_NE(s, nullptr) << name;
    EXPECT_TRUE(s->find("guarantees")->find("all_met")->asBool()) << name;
    EXPECT_TRUE(fs::exists(dir / "out" / (std::string(name) + ".glb"))) << name;
    auto mesh = io::readPly((dir / "out" / "surfaces" / (std::string(name) + ".ply")).string());
    ASSERT_TRUE(mesh.isOk()) << mesh.message();
    std::map<std::pair<int, int>, int> directed;
    double volume = 0;
    for (const auto& t : mesh->triangles) {
      for (int c = 0; c < 3; ++c) ++directed[{t[c], t[(c + 1) % 3]}];
      const Eigen::Vector3d &a = mesh->vertices[t[0]], &b = mesh->vertices[t[1]], &c = mesh->vertices[t[2]];
      volume += a.dot(b.cross(c)) / 6.0;
    }
    int bad = 0;
    for (const auto& [e, n] : directed) {
      auto back = directed.find({e.second, e.first});
      if (n != 1 || back == directed.end() || back->second != 1) ++bad;
    }
    EXPECT_EQ(bad, 0) << name << ": edges not used once each way";
    const double voxelMl = seg.find(name)->find("volume_ml")->asNumber();
    EXPECT_NEAR(volume / 1000.0, voxelMl, 0.01 * voxelMl) << name;
  }

  // Other sections of the same solids (issue 19; all 36 axis x spacing x solid rows: tools/bench/topology_sweep.py):
  // a few rows that once failed, each a different way the sections cut a piece off. The surface must reach the
  // solid's own digital topology, recounted above: reconstruct writes it only when every guarantee holds.
  //   pial x 0.8: a cavity whose chosen channel the slab's checks left out (step 5's recount reopens it);
  //   pial y 0.9: a Delaunay slab rebuilt as prisms opens its pocket and closes another (step 5's second try);
  //   pial x 0.5: pockets of a one-voxel tube, 15-18 mm from any other piece of the complement (widened reach).
  struct Row {
    const char *solid, *axis, *spacing;
  };
  for (const Row& row : {Row{"pial", "x", "0.8"}, Row{"pial", "y", "0.9"}, Row{"pial", "x", "0.5"}}) {
    const std::string tag = std::string(row.solid) + "_" + row.axis + "_" + row.spacing;
    const fs::path stack = dir / (tag + ".json"), ply = dir / (tag + ".ply"), rep = dir / (tag + ".report.json");
    test::CliRun cut = test::runCli("contours --quiet --solid '" +
                                        (dir / "out" / "segment" / (std::string(row.solid) + ".nii.gz")).string() +
                                        "' --axis " + row.axis + " --spacing " + row.spacing + " --name " +
                                        row.solid + " --out '" + stack.string() + "'",
                                    dir);
    EXPECT_EQ(cut.code, 0) << tag << ": " << cut.err;
    if (cut.code != 0) continue;
    const VolumeTopology& t = digital[row.solid];
    test::CliRun rec = test::runCli("reconstruct --quiet --contours '" + stack.string() + "' --out '" + ply.string() +
                                        "' --report '" + rep.string() + "' --open-cavities --cut-tunnels" +
                                        " --solid-topology " + std::to_string(t.components) + "," +
                                        std::to_string(t.tunnels) + "," + std::to_string(t.cavities),
                                    dir);
    EXPECT_EQ(rec.code, 0) << tag << ": " << rec.err;
    auto report = parseJson(test::slurp(rep));
    EXPECT_TRUE(report.isOk()) << tag << ": " << report.message();
    const Json* g = report.isOk() ? report->find("guarantees") : nullptr;
    EXPECT_NE(g, nullptr) << tag;
    if (g) {
      EXPECT_TRUE(g->find("all_met")->asBool()) << tag << ": " << g->find("first_failure")->asString();
      EXPECT_EQ(g->find("components")->asNumber(), t.components) << tag;
      EXPECT_EQ(g->find("genus")->asNumber(), t.tunnels) << tag;
      EXPECT_EQ(g->find("cavities")->asNumber(), t.cavities) << tag;
    }
    EXPECT_TRUE(fs::exists(ply)) << tag;
    for (const fs::path& f : {stack, ply, rep}) fs::remove(f);
  }

  // Anatomy: written, and checked from its files alone; its own nesting summary strict outside the defects it
  // reports.
  const Json* anatomy = report->find("anatomy");
  ASSERT_NE(anatomy, nullptr);
  ASSERT_TRUE(anatomy->find("written")->asBool()) << anatomy->find("error")->asString();
  const Json* nested = anatomy->find("nesting")->find("after_outside_defects");
  ASSERT_NE(nested, nullptr);
  EXPECT_EQ(nested->find("outside")->asNumber(), 0);
  EXPECT_EQ(nested->find("on")->asNumber(), 0);
  EXPECT_FALSE(nested->find("surfaces_intersect")->asBool());
  test::checkColin27Anatomy(dir / "out" / "anatomy");

  // Macro elements: written, and checked from their files alone.
  const Json* macro = report->find("macro_elements");
  ASSERT_NE(macro, nullptr);
  ASSERT_TRUE(macro->find("written")->asBool()) << macro->find("error")->asString();
  test::checkColin27MacroElements(dir / "out" / "macro_elements", dir / "out" / "anatomy");

  // Elements: written and passing `inspect` (the five properties, no inverted element), or refused with the
  // guarantee named and no model file left (issue 16: today Colin27's pial patches fold, so it is refused).
  const Json* model = report->find("model");
  ASSERT_NE(model, nullptr);
  const fs::path modelDir = dir / "out" / "model";
  if (model->find("written")->asBool()) {
    test::CliRun inspect = test::runCli("inspect '" + (modelDir / "model.json").string() + "'", dir);
    EXPECT_EQ(inspect.code, 0) << inspect.err;
    auto json = parseJson(inspect.out);
    ASSERT_TRUE(json.isOk()) << json.message();
    EXPECT_EQ(json->find("quality")->find("inverted")->asNumber(), 0);
    EXPECT_EQ(json->find("neighbours_not_symmetric")->asNumber(), 0);
    // The demo population (pyramid.nrn) in the model's drawer tree.
    const Json* neurons = report->find("neurons");
    ASSERT_NE(neurons, nullptr);
    if (fs::exists("/usr/share/nrn/demo/pyramid.nrn")) {
      ASSERT_TRUE(neurons->find("written")->asBool()) << neurons->find("error")->asString();
      EXPECT_GT(neurons->find("count")->asNumber(), 0);
      auto index = parseJson(test::slurp(dir / "out" / "neurons" / "index.json"));
      ASSERT_TRUE(index.isOk()) << index.message();
      EXPECT_EQ(index->find("cells")->asNumber(), neurons->find("count")->asNumber());
    }
  } else {
    const std::string error = model->find("error")->asString();
    EXPECT_NE(error.find("inverted"), std::string::npos) << error;
    for (const char* f : {"model.json", "model.geometry.bin", "model.glb", "model.vtu", "model.msh"})
      EXPECT_FALSE(fs::exists(modelDir / f)) << f << " left by a refused model";
    EXPECT_NE(r.err.find("elements not written"), std::string::npos) << r.err;
    // No model, no population: the block says why and the earlier tree is gone.
    const Json* neurons = report->find("neurons");
    ASSERT_NE(neurons, nullptr);
    EXPECT_FALSE(neurons->find("written")->asBool());
    EXPECT_EQ(neurons->find("error")->asString(), "no model: " + error);
    EXPECT_FALSE(fs::exists(dir / "out" / "neurons")) << "an earlier run's neurons left by a refused model";
  }
}

}  // namespace
}  // namespace bf
