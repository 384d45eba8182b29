// The population shared by `brainforest neurons place` and `build` (neurons/cell_population.h) and build's
// neuron stage (native/neurons/demo_population.h) on the analytic shell sector model
// (tests/support/analytic_hex_model.h: white 40 mm, pial 43 mm, two gyri of known volume).  placePopulation:
// every soma inside its element, each gyrus's density within 5 % of the target, the same files as `neurons
// place` writes.  The demo stage: Debian's pyramid.nrn (read without NEURON) at a density giving build's
// scale of population, written as a drawer tree with every soma inside its element, timed; with the model
// refused, {written: false, error: "no model: ..."} and an earlier run's tree removed (the logic `build` runs
// on Colin27, whose elements stage refuses today, without the 7 minutes of BuildColin27).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <map>

#include "../support/analytic_hex_model.h"
#include "cli_runner.h"
#include "sector_model_folder.h"
#include "core/json.h"
#include "elements/model_files.h"
#include "elements/point_location.h"
#include "io/file_io.h"
#include "neurons/cell_population.h"
#include "neurons/demo_population.h"
#include "neurons/swc.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

test::ShellSector shell() { return test::neuronShell(); }

// A small template (um): soma, an apical trunk of 400 um along +y, two basal branches.
SwcCell smallTemplate() {
  SwcCell c;
  auto add = [&](int type, Eigen::Vector3d x, int parent) {
    SwcPoint p;
    p.id = static_cast<long long>(c.points.size()) + 1;
    p.type = type;
    p.position = x;
    p.radius = 1;
    p.parent = parent;
    c.points.push_back(p);
    return static_cast<int>(c.points.size()) - 1;
  };
  int prev = add(kSwcSoma, {0, 0, 0}, -1);
  for (int k = 1; k <= 8; ++k) prev = add(kSwcApical, {0, 50.0 * k, 0}, prev);
  for (double sx : {-1.0, 1.0}) {
    prev = 0;
    for (int k = 1; k <= 3; ++k) prev = add(kSwcBasal, {sx * 30 * k, -10.0 * k, 0}, prev);
  }
  return c;
}

// Every soma of the tree's drawer files inside the element of its file; cells per gyrus (index.json's).
struct TreeCheck {
  size_t cells = 0, somaOutside = 0;
  std::map<int, double> gyrusCells;
};
TreeCheck checkTree(const HexModel& model, const std::vector<std::pair<std::string, std::string>>& files) {
  TreeCheck t;
  auto index = parseJson(files.back().second);
  EXPECT_TRUE(index.isOk());
  if (!index) return t;
  std::map<std::string, std::string> byPath(files.begin(), files.end());
  PointLocator locator(model);
  for (const Json& e : index->find("elements")->asArray()) {
    const int element = static_cast<int>(e.find("id")->asNumber());
    const std::string path = e.find("file")->asString();
    auto f = parseSwc(byPath[path], path);
    EXPECT_TRUE(f.isOk()) << f.message();
    if (!f) continue;
    EXPECT_EQ(f->cells.size(), static_cast<size_t>(e.find("cells")->asNumber()));
    for (const SwcCell& c : f->cells) {
      ++t.cells;
      Eigen::Vector3d p;
      if (!locator.invert(element, c.points[0].position, p, 1e-9)) ++t.somaOutside;
    }
  }
  for (const Json& g : index->find("gyri")->asArray())
    t.gyrusCells[static_cast<int>(g.find("id")->asNumber())] = g.find("cells")->asNumber();
  return t;
}

// The analytic volume of gyrus `id` of the sector (ME column id - 1: half the theta range), whole depth.
double gyrusVolume(const test::ShellSector& s, int id) {
  const double ta = s.theta0 + (id - 1) * 0.5 * (s.theta1 - s.theta0), tb = ta + 0.5 * (s.theta1 - s.theta0);
  return (s.rp * s.rp * s.rp - s.rw * s.rw * s.rw) / 3 * (std::cos(ta) - std::cos(tb)) * (s.phi1 - s.phi0);
}

using ModelFolder = test::SectorModelFolder;
const ModelFolder& modelFolder() {
  static const ModelFolder f = test::writeSectorModelFolder("demo_population_model");
  return f;
}

TEST(CellPopulation, SomataInTheirElementsDensityPerGyrusAndTheFilesOfNeuronsPlace) {
  const ModelFolder& m = modelFolder();
  ASSERT_TRUE(m.ok);
  const fs::path dir = test::scratchDir("cell_population");
  const std::string cellPath = (dir / "cell.swc").string();
  SwcFile cellFile;
  cellFile.cells.push_back(smallTemplate());
  ASSERT_TRUE(io::writeFileAtomic(cellPath, writeSwc(cellFile)).isOk());
  PlacementOptions o;
  o.density = 3;
  o.seed = 9;
  Json index = Json::object().set("model", m.json.string()).set("command", "place").set("template", cellPath);
  auto population = placePopulation(m.model, smallTemplate(), o, "cell.swc", index);
  ASSERT_TRUE(population.isOk()) << population.message();
  const test::ShellSector s = shell();
  EXPECT_NEAR(population->volumeMm3, s.volume(), 1e-3 * s.volume());
  const TreeCheck t = checkTree(m.model, population->tree.files);
  EXPECT_EQ(t.cells, population->cells);
  EXPECT_GT(t.cells, 8000u);
  EXPECT_EQ(t.somaOutside, 0u);
  ASSERT_EQ(t.gyrusCells.size(), 2u);
  for (const auto& [id, cells] : t.gyrusCells)
    EXPECT_NEAR(cells / gyrusVolume(s, id) / o.density, 1.0, 0.05) << "gyrus " << id;
  // `neurons place` with the same options writes these very files.
  const auto run = test::runCli("neurons place --model '" + m.json.string() + "' --cell '" + cellPath +
                                    "' --density 3 --seed 9 --out '" + (dir / "cli").string() + "'",
                                dir);
  ASSERT_EQ(run.code, 0) << run.err;
  for (const auto& [path, bytes] : population->tree.files)
    EXPECT_TRUE(test::slurp(dir / "cli" / path) == bytes) << path;
  std::printf("placePopulation: %zu cells in %zu drawers, gyri %g and %g cells\n", t.cells,
              population->tree.files.size() - 1, t.gyrusCells.begin()->second, t.gyrusCells.rbegin()->second);
}

// Build's template (pyramid.nrn; without Debian's neuron package a synthetic SWC stands in) at 0.2 per mm^3
// on the 3,000 mm^3 sector: about 600 cells, the size of build's population on a hemisphere at kDemoDensity.
TEST(DemoPopulation, PlacesTheRealCellIntoTheDrawerTreeOfAWrittenModel) {
  const ModelFolder& m = modelFolder();
  ASSERT_TRUE(m.ok);
  const fs::path dir = test::scratchDir("demo_population");
  DemoPopulationOptions o;
  if (!fs::exists(kDemoCell)) {
    std::printf("%s missing: a synthetic template stands in\n", kDemoCell);
    SwcFile f;
    f.cells.push_back(smallTemplate());
    o.cell = (dir / "template.swc").string();
    ASSERT_TRUE(io::writeFileAtomic(o.cell, writeSwc(f)).isOk());
  }
  o.density = 0.2;
  const std::string out = (dir / "out" / "neurons").string();
  auto block = runDemoPopulation(&m.model, "", m.json.string(), out, o);
  ASSERT_TRUE(block.isOk()) << block.message();
  ASSERT_TRUE(block->find("written")->asBool()) << block->find("error")->asString();
  EXPECT_EQ(block->find("dir")->asString(), out);
  const double count = block->find("count")->asNumber();
  EXPECT_GT(count, 500);
  // Read back from the files written.
  auto index = parseJson(test::slurp(fs::path(out) / "index.json"));
  ASSERT_TRUE(index.isOk());
  EXPECT_EQ(index->find("cells")->asNumber(), count);
  EXPECT_EQ(index->find("command")->asString(), "build");
  std::vector<std::pair<std::string, std::string>> files;
  for (const Json& e : index->find("elements")->asArray())
    files.emplace_back(e.find("file")->asString(), test::slurp(fs::path(out) / e.find("file")->asString()));
  files.emplace_back("index.json", test::slurp(fs::path(out) / "index.json"));
  const TreeCheck t = checkTree(m.model, files);
  EXPECT_EQ(static_cast<double>(t.cells), count);
  EXPECT_EQ(t.somaOutside, 0u);
  const test::ShellSector s = shell();
  for (const auto& [id, cells] : t.gyrusCells)
    EXPECT_NEAR(cells / gyrusVolume(s, id) / o.density, 1.0, 0.05) << "gyrus " << id;
  // Nothing but the tree beside it (the temporary folder renamed into place).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "out"), fs::directory_iterator()), 1);
  std::printf("demo population: %g cells of %g points (%g points) in %g drawers, %g clamped, %.2f s\n", count,
              block->find("template_points")->asNumber(), block->find("points")->asNumber(),
              block->find("drawers")->asNumber(), block->find("clamped_points")->asNumber(),
              block->find("time_s")->asNumber());
}

void plantTree(const fs::path& dir) {
  fs::create_directories(dir / "Frontal" / "G" / "ME");
  ASSERT_TRUE(io::writeFileAtomic((dir / "index.json").string(), "{\"stale\": true}\n").isOk());
  ASSERT_TRUE(
      io::writeFileAtomic((dir / "Frontal" / "G" / "ME" / "fe-000001.swc").string(), "1 1 0 0 0 1 -1\n")
          .isOk());
}

TEST(DemoPopulation, RefusedModelOrMissingCellLeavesNoStaleTree) {
  const fs::path dir = test::scratchDir("demo_population_refused");
  const fs::path neurons = dir / "out" / "neurons";
  plantTree(neurons);
  auto block = runDemoPopulation(nullptr, "no inverted elements: 3 of 120 elements fold",
                                 "out/model/model.json", neurons.string());
  ASSERT_TRUE(block.isOk()) << block.message();
  EXPECT_FALSE(block->find("written")->asBool());
  EXPECT_EQ(block->find("error")->asString(), "no model: no inverted elements: 3 of 120 elements fold");
  EXPECT_TRUE(block->find("removed_stale")->asBool());
  EXPECT_FALSE(fs::exists(neurons)) << "an earlier run's drawer tree must not look current";
  // Nothing to remove: no removed_stale; a folder that is no drawer tree (no index.json) is left alone.
  fs::create_directories(neurons);
  ASSERT_TRUE(io::writeFileAtomic((neurons / "notes.txt").string(), "mine\n").isOk());
  auto again = runDemoPopulation(nullptr, "the macro elements were not written", "m.json", neurons.string());
  ASSERT_TRUE(again.isOk());
  EXPECT_EQ(again->find("removed_stale"), nullptr);
  EXPECT_TRUE(fs::exists(neurons / "notes.txt"));
  fs::remove_all(neurons);
  // A model, but the template missing (Debian's neuron package not installed): not written, why, no stale
  // tree.
  const ModelFolder& m = modelFolder();
  ASSERT_TRUE(m.ok);
  plantTree(neurons);
  DemoPopulationOptions o;
  o.cell = (dir / "no_such_cell.nrn").string();
  auto missing = runDemoPopulation(&m.model, "", m.json.string(), neurons.string(), o);
  ASSERT_TRUE(missing.isOk());
  EXPECT_FALSE(missing->find("written")->asBool());
  EXPECT_NE(missing->find("error")->asString().find("no_such_cell.nrn: no such file"), std::string::npos)
      << missing->find("error")->asString();
  EXPECT_FALSE(fs::exists(neurons));
}

}  // namespace
}  // namespace bf
