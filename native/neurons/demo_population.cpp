// `brainforest build`'s demo population (neurons/demo_population.h): the template read (ntscable hoc or SWC),
// placed by placePopulation over the whole model (layer 0:1), written by io::writeDirectoryAtomic.
#include "neurons/demo_population.h"

#include <chrono>
#include <filesystem>

#include "io/file_io.h"
#include "neurons/cell_population.h"
#include "neurons/ntscable_cell.h"
#include "neurons/swc.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

Result<SwcFile> readTemplate(const DemoPopulationOptions& o) {
  std::error_code ec;
  if (!fs::exists(o.cell, ec))
    return Result<SwcFile>::fail(o.cell +
                                 ": no such file (Debian's neuron package ships it: tools/install_deps.sh)");
  auto text = io::readTextFile(o.cell);
  if (!text) return Result<SwcFile>::failFrom(text);
  if (fs::path(o.cell).extension() == ".swc") return parseSwcCell(*text, o.cell);
  return parseNtscableCell(*text, o.cell, o.apicalTree);
}

// An earlier run's drawer tree (a folder holding index.json), removed; anything else in `dir` stays.
Result<bool> removeStaleTree(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(fs::path(dir) / "index.json", ec)) return false;
  fs::remove_all(dir, ec);
  if (ec) return Result<bool>::fail(dir + ": cannot remove an earlier run's drawer tree: " + ec.message());
  return true;
}

}  // namespace

Result<Json> runDemoPopulation(const HexModel* model, const std::string& modelError,
                               const std::string& modelPath, const std::string& dir,
                               const DemoPopulationOptions& options, const Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  Json block = Json::object();
  Status status = Status::ok();
  if (!model) {
    status = Status::fail("no model: " + modelError);
  } else if (auto cell = readTemplate(options); !cell) {
    status = cell.status();
  } else {
    PlacementOptions placement;
    placement.density = options.density;
    placement.seed = options.seed;
    Json index = Json::object().set("model", modelPath).set("command", "build").set("template", options.cell);
    auto population =
        placePopulation(*model, cell->cells[0], placement, fs::path(options.cell).filename().string(),
                        std::move(index), kMaxPopulationPoints, progress);
    if (!population) {
      status = population.status();
    } else if (auto s = io::writeDirectoryAtomic(dir, population->tree.files, "index.json"); !s) {
      status = s;
    } else {
      block.set("written", true)
          .set("dir", dir)
          .set("template", options.cell)
          .set("template_points", cell->cells[0].points.size())
          .set("density_per_mm3", options.density)
          .set("seed", static_cast<double>(options.seed))
          .set("count", population->cells)
          .set("points", population->tree.points)
          .set("drawers", population->tree.index.find("elements")->size())
          .set("volume_mm3", population->volumeMm3)
          .set("clamped_points", population->clampedPoints);
    }
  }
  if (!status) {
    block.set("written", false).set("error", status.message());
    auto removed = removeStaleTree(dir);
    if (!removed) return Result<Json>::failFrom(removed);
    if (*removed) block.set("removed_stale", true);
  }
  block.set("time_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return block;
}

}  // namespace bf
