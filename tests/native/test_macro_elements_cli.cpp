// `brainforest macro-elements` end to end on the analytic anatomy phantom
// (tests/support/analytic_anatomy.h: gyri bounded by the fundus circles,
// crests as lines of symmetry, exact normal columns), checked by code that
// does not share the stage's: the patches are read back from the JSON and
// evaluated here, neighbours compared along their shared sides, vertices
// compared with their patch at the (u, v) of the uv file, elements with the
// analytic gyri and slopes.  And each refused input: one line, exit 1,
// nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "anatomy/anatomy_json.h"
#include "cli_runner.h"
#include "macro_element_checks.h"
#include "phantom_folders.h"
#include "core/json.h"
#include "io/file_io.h"
#include "io/gifti_io.h"
#include "io/mesh_writers.h"
#include "splines/bspline_surface.h"
#include "../support/analytic_anatomy.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

const test::AnatomyPhantom& phantom() {
  static const test::AnatomyPhantom ph = [] {
    test::PhantomOptions o;
    o.targetEdge = 1.0;
    return test::makeAnatomyPhantom(o);
  }();
  return ph;
}

struct StageRun {
  fs::path dir, out;
  test::CliRun cli;
  Json json;
};

const StageRun& phantomRun() {
  static const StageRun run = [] {
    StageRun r;
    r.dir = test::scratchDir("macro_elements_cli_phantom");
    const auto& ph = phantom();
    test::writeAnatomyFolder(r.dir / "", ph, test::analyticAnatomy(ph));
    r.out = r.dir / "macro";
    r.cli = test::runCli("macro-elements --quiet --anatomy '" + r.dir.string() + "' --out '" + r.out.string() + "'",
                         r.dir);
    r.json = test::readMacroElementsJson(r.out);
    return r;
  }();
  return run;
}

TEST(MacroElementsCli, PhantomLayoutIsConformingAndEveryElementInOneGyrusAndSlope) {
  const StageRun& r = phantomRun();
  ASSERT_EQ(r.cli.code, 0) << r.cli.err;
  ASSERT_TRUE(r.json.isObject());
  const auto& ph = phantom();
  const Json& layout = *r.json.find("layout");
  EXPECT_EQ(layout.find("t_junctions")->asNumber(), 0);
  const auto& mes = r.json.find("macro_elements")->asArray();
  EXPECT_EQ(layout.find("macro_elements")->asNumber(), static_cast<double>(mes.size()));
  std::map<int, int> perGyrus;
  for (const Json& m : mes) ++perGyrus[static_cast<int>(m.find("gyrus")->asNumber())];
  for (int g = 2; g <= ph.N(); ++g) EXPECT_GE(perGyrus[g], 2) << "band " << g << " not split along its crest";
  // Purity, from the label file: the anatomy's vertices (the first #V) more than 1.5 mm from a fundus or crest.
  auto labels = io::readGiftiLabels((r.out / "white.macro_elements.label.gii").string());
  ASSERT_TRUE(labels) << labels.message();
  const std::vector<int> gyri = ph.vertexGyri(), slopes = ph.vertexSlopes();
  std::map<int, std::map<std::pair<int, int>, int>> votes;
  for (size_t v = 0; v < ph.white.vertices.size(); ++v) {
    const Eigen::Vector3d p = ph.white.vertices[v];
    if (gyri[v] > 0) EXPECT_GT(labels->keys[v], 0) << "neocortical vertex " << v << " in no element";
    if (labels->keys[v] == 0 || ph.distanceToFundus(p, test::PhantomSurface::White) < 1.5) continue;
    const bool cap = gyri[v] == 1 || gyri[v] == ph.N() + 1;
    if (!cap && ph.distanceToCrest(p, gyri[v], test::PhantomSurface::White) < 1.5) continue;
    ++votes[labels->keys[v]][{gyri[v], cap ? 0 : slopes[v]}];
  }
  for (const auto& [id, byClass] : votes) {
    int total = 0, best = 0;
    for (const auto& [cls, n] : byClass) total += n, best = std::max(best, n);
    EXPECT_GE(best, 0.99 * total) << "element " << id;
  }
}

TEST(MacroElementsCli, PhantomSharedSidesAreOneCurveWithOneTangentPlane) {
  const StageRun& r = phantomRun();
  ASSERT_EQ(r.cli.code, 0) << r.cli.err;
  for (const char* surface : {"white", "pial"}) {
    const test::SeamCheck c = test::checkSharedSides(r.json, surface);
    EXPECT_GT(c.sharedSides, 0);
    EXPECT_LE(c.gapMax, 1e-6) << surface;
    EXPECT_LE(c.angleP95, 1.0) << surface;
    std::printf("%s: %d shared sides, gap max %.3g mm, tangent angle p95 %.3g deg, max %.3g deg\n", surface,
                c.sharedSides, c.gapMax, c.angleP95, c.angleMax);
  }
}

TEST(MacroElementsCli, PhantomPatchesPassWithin0_3MmOfTheirVertices) {
  const StageRun& r = phantomRun();
  ASSERT_EQ(r.cli.code, 0) << r.cli.err;
  for (const char* surface : {"white", "pial"}) {
    const test::VertexFitCheck c = test::checkVertexFits(r.out, r.json, surface);
    EXPECT_GT(c.labelled, 0);
    EXPECT_EQ(c.unlabelledFinite, 0);
    EXPECT_EQ(c.outOfRange, 0);
    // The closest-point (u, v) of the final patch (not the parameterization, which the stage checks one-to-one)
    // folds where a patch corner is flat (the caps' corners at their sides' middles): a few per thousand.
    EXPECT_LE(c.flippedTriangles, 0.005 * c.triangles) << surface << " of " << c.triangles;
    EXPECT_LE(c.p95, 0.3) << surface;
    std::printf("%s: |patch(u,v) - vertex| p95 %.3f mm, max %.3f mm over %d vertices; %d of %d (u,v) triangles flipped\n",
                surface, c.p95, c.max, c.labelled, c.flippedTriangles, c.triangles);
  }
}

TEST(MacroElementsCli, PhantomPialCornersAreTheColumnEndsOfTheWhiteOnes) {
  const StageRun& r = phantomRun();
  ASSERT_EQ(r.cli.code, 0) << r.cli.err;
  const auto& ph = phantom();
  for (const Json& m : r.json.find("macro_elements")->asArray())
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d w = test::macroVec((*m.find("corners")->find("white"))[i]),
                            p = test::macroVec((*m.find("corners")->find("pial"))[i]);
      EXPECT_LT((p - ph.columnEnd(w)).norm(), 0.25) << "element " << m.find("id")->asNumber() << " corner " << i;
      EXPECT_NEAR((p - w).norm(), ph.t(), 0.3);
    }
}

// ---- refusals: one line, exit 1, nothing written ----

void expectRefused(const std::string& name, const std::function<void(const fs::path&)>& corrupt,
                   const std::string& expected, const std::string& extraArgs = "") {
  const fs::path dir = test::scratchDir("macro_elements_cli_" + name);
  const auto& ph = phantom();
  test::writeAnatomyFolder(dir / "", ph, test::analyticAnatomy(ph));
  corrupt(dir);
  const fs::path out = dir / "macro";
  const test::CliRun r = test::runCli(
      "macro-elements --quiet --anatomy '" + dir.string() + "' --out '" + out.string() + "'" + extraArgs, dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "output written for a refused input";
}

TEST(MacroElementsCli, SameInputGivesTheSameBytes) {
  // The stage fits, blends and reparameterizes on threads: its files must not depend on them (nor carry
  // timings: those are in the stdout summary).  The second run on one thread, the first on the cores.
  const StageRun& r = phantomRun();
  ASSERT_EQ(r.cli.code, 0) << r.cli.err;
  const fs::path again = test::scratchDir("macro_elements_cli_again") / "macro";
  const auto run = test::runCli("macro-elements --quiet --anatomy '" + r.dir.string() + "' --out '" + again.string() + "'",
                                again.parent_path(), "BRAINFOREST_THREADS=1 ");
  ASSERT_EQ(run.code, 0) << run.err;
  for (const char* f : {"macro_elements.json", "white.surf.gii", "pial.surf.gii", "white.macro_elements.label.gii",
                        "pial.macro_elements.label.gii", "white.uv.func.gii", "pial.uv.func.gii"})
    EXPECT_TRUE(test::slurp(r.out / f) == test::slurp(again / f)) << f;
}

TEST(MacroElementsCli, RefusesAMissingFile) {
  expectRefused("missing", [](const fs::path& d) { fs::remove(d / "white.columns.func.gii"); },
                "missing white.columns.func.gii");
}

TEST(MacroElementsCli, RefusesLabelsOfAnotherSurface) {
  expectRefused("mismatched", [](const fs::path& d) {
    std::vector<int> keys(phantom().white.vertices.size() - 1, 1);
    ASSERT_TRUE(io::writeGiftiLabels((d / "white.gyri.label.gii").string(), keys,
                                     io::gyralLabelTable(test::analyticAnatomy(phantom())), "CortexRight"));
  }, "white.gyri.label.gii");
}

TEST(MacroElementsCli, RefusesAGyrusThatIsNotADisk) {
  expectRefused("not_a_disk", [](const fs::path& d) {
    // Band 3 given a second component: a patch of band 5's vertices.
    GyralAnatomy a = test::analyticAnatomy(phantom());
    const auto& ph = phantom();
    for (size_t v = 0; v < ph.white.vertices.size(); ++v)
      if (a.whiteLabels[v] == 5 && ph.distanceToCrest(ph.white.vertices[v], 5, test::PhantomSurface::White) < 2 &&
          ph.white.vertices[v].y() > 20)
        a.whiteLabels[v] = 3;
    ASSERT_TRUE(io::writeGiftiLabels((d / "white.gyri.label.gii").string(), a.whiteLabels, io::gyralLabelTable(a), "CortexRight"));
  }, "is not a disk");
}

TEST(MacroElementsCli, RefusesColumnsThatDoNotMatchTheSurfaces) {
  expectRefused("columns", [](const fs::path& d) {
    std::vector<io::NamedVertexArray> xyz(3);
    const char* names[3] = {"x", "y", "z"};
    const auto& ph = phantom();
    for (int c = 0; c < 3; ++c) {
      xyz[c].name = names[c];
      for (const auto& p : ph.pial.vertices) xyz[c].values.push_back(p[c] + (c == 0 ? 0.7 : 0));  // off the pial
    }
    ASSERT_TRUE(io::writeGiftiMetrics((d / "white.columns.func.gii").string(), xyz));
  }, "from the pial surface");
}

TEST(MacroElementsCli, RefusesInwardColumnsThatDoNotMatchTheSurfaces) {
  expectRefused("pial_columns", [](const fs::path& d) {
    std::vector<io::NamedVertexArray> xyz(3);
    const char* names[3] = {"x", "y", "z"};
    const auto& ph = phantom();
    for (int c = 0; c < 3; ++c) {
      xyz[c].name = names[c];
      for (const auto& p : ph.white.vertices) xyz[c].values.push_back(p[c] + (c == 0 ? 0.7 : 0));  // off the white
    }
    ASSERT_TRUE(io::writeGiftiMetrics((d / "pial.columns.func.gii").string(), xyz));
  }, "from the white surface");
}

TEST(MacroElementsCli, RefusesABadSmoothing) {
  expectRefused("smoothing", [](const fs::path&) {}, "--relative-smoothing: expected a number > 0, got -1",
                " --relative-smoothing -1");
}

}  // namespace
}  // namespace bf
