// `brainforest neurons assign|place`: neuron populations in the finite-element model, written as a drawer
// tree (docs/formats.md "SWC cells and drawer trees").  `assign` puts each given cell in the element holding
// its soma (elements/point_location, as `brainforest locate`); `place` makes a synthetic population of copies
// of a template cell (neurons/cell_population).  A JSON summary goes to stdout; on any error nothing is
// written (the tree goes to a temporary folder first, io::writeDirectoryAtomic).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "cli/args.h"
#include "cli/commands.h"
#include "core/parallel.h"
#include "elements/model_files.h"
#include "elements/point_location.h"
#include "io/file_io.h"
#include "neurons/cell_placement.h"
#include "neurons/cell_population.h"
#include "neurons/drawer_tree.h"
#include "neurons/swc.h"

namespace bf::cli {
namespace {

namespace fs = std::filesystem;

const char* kNeuronsUsage =
    "usage: brainforest neurons assign --model DIR3/model.json --swc FILE_OR_DIR [FILE_OR_DIR...]\n"
    "                                  [--units um|mm] --out DIR4\n"
    "       brainforest neurons place --model DIR3/model.json --cell CELL.swc\n"
    "                                 (--density PER_MM3 | --per-element N) [--layer W0:W1] [--seed S] --out "
    "DIR4\n"
    "assign: each cell of the SWC files (a folder: its *.swc files) goes to the element holding its soma\n"
    "(the root), with the soma's local (u, v, w) and every point's element and (u, v, w) "
    "(fe-NNNNNN.local.csv);\n"
    "cells are in world coordinates, in um (--units um, SWC's convention) or mm.\n"
    "place: copies of the template cell (one root, um), somata uniform by volume over the elements (in the\n"
    "depth range W0:W1 of their macro elements, default 0:1, white to pial), apical axis along the local w\n"
    "direction, points mapped through the macro element's (u, v, w) grid; --seed S (default 1) reproduces "
    "it.\n"
    "Both write the drawer tree DIR4: <lobe>/<gyrus>/<macro element>/fe-NNNNNN.swc (world mm), index.json.\n";

constexpr size_t kMaxPoints = kMaxPopulationPoints;  // neurons/cell_population.h

Result<HexModel> loadModel(const std::string& modelPath) {
  auto json = io::readJsonFile(modelPath);
  if (!json) return Result<HexModel>::failFrom(json);
  const std::string geometryPath = (fs::path(modelPath).parent_path() / "model.geometry.bin").string();
  auto geometry = io::readTextFile(geometryPath);
  if (!geometry) return Result<HexModel>::failFrom(geometry);
  return parseModel(*json, modelPath, *geometry, geometryPath);
}

bool parseLayer(const std::string& text, double& w0, double& w1) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos) return false;
  const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
  char *ea = nullptr, *eb = nullptr;
  w0 = std::strtod(a.c_str(), &ea);
  w1 = std::strtod(b.c_str(), &eb);
  return !a.empty() && !b.empty() && *ea == 0 && *eb == 0 && std::isfinite(w0) && std::isfinite(w1) &&
         w0 >= 0 && w1 <= 1 && w0 < w1;
}

int runAssign(const Argv& argv) {
  auto args = Args::parse(argv, {"model", "swc", "out", "units"}, {"help"});
  if (!args) return fail("neurons assign: " + args.message() + "\n" + kNeuronsUsage);
  if (args->has("help")) {
    std::fputs(kNeuronsUsage, stdout);
    return 0;
  }
  for (const char* required : {"model", "swc", "out"})
    if (!args->has(required))
      return fail(std::string("neurons assign: --") + required + " is required\n" + kNeuronsUsage);
  const std::string units = args->get("units", "um");
  if (units != "um" && units != "mm") return fail("neurons assign: --units: expected um or mm, got " + units);
  const double scale = units == "um" ? 1e-3 : 1.0;
  std::vector<std::string> inputs = {args->get("swc")};
  for (const std::string& p : args->positional()) inputs.push_back(p);
  std::vector<std::string> files;
  for (const std::string& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (const auto& entry : fs::directory_iterator(in, ec))
        if (entry.is_regular_file() && entry.path().extension() == ".swc")
          found.push_back(entry.path().string());
      if (found.empty()) return fail("neurons assign: " + in + ": no .swc file in this folder");
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::exists(in, ec)) {
      files.push_back(in);
    } else {
      return fail("neurons assign: " + in + ": no such file or folder");
    }
  }
  auto model = loadModel(args->get("model"));
  if (!model) return fail("neurons assign: " + model.message());

  std::vector<DrawerCell> cells;
  size_t points = 0;
  for (size_t f = 0; f < files.size(); ++f) {
    auto text = io::readTextFile(files[f]);
    if (!text) return fail("neurons assign: " + text.message());
    auto swc = parseSwc(*text, files[f]);
    if (!swc) return fail("neurons assign: " + swc.message());
    cells.reserve(cells.size() + swc->cells.size());
    for (size_t c = 0; c < swc->cells.size(); ++c) {
      points += swc->cells[c].points.size();
      if (points > kMaxPoints)
        return fail("neurons assign: more than " + std::to_string(kMaxPoints) + " points in the cells given");
      DrawerCell d;
      d.cell = std::move(swc->cells[c]);
      for (SwcPoint& p : d.cell.points) {
        p.position *= scale;
        p.radius *= scale;
      }
      d.source = static_cast<int>(f);
      d.sourceCell = static_cast<int>(c) + 1;
      cells.push_back(std::move(d));
    }
  }
  PointLocator locator(*model);
  // The soma, then every other point (in the soma's element or elsewhere): the cell in local coordinates.
  parallelFor(cells.size(), [&](size_t i) {
    DrawerCell& c = cells[i];
    c.soma = locator.locate(c.cell.points[0].position);
    if (!c.soma.element) return;
    c.pointLocations.resize(c.cell.points.size());
    c.pointLocations[0] = c.soma;
    for (size_t k = 1; k < c.cell.points.size(); ++k)
      c.pointLocations[k] = locator.locate(c.cell.points[k].position);
  });
  std::vector<std::string> sources;
  for (const std::string& f : files) sources.push_back(fs::path(f).filename().string());
  Json index =
      Json::object().set("model", args->get("model")).set("command", "assign").set("input_units", units);
  DrawerTree tree = buildDrawerTree(*model, cells, sources, std::move(index));
  if (auto s = io::writeDirectoryAtomic(args->get("out"), tree.files, "index.json"); !s)
    return fail("neurons assign: " + s.message());
  std::printf("%s\n", Json::object()
                          .set("cells", static_cast<double>(cells.size()))
                          .set("assigned", tree.assigned)
                          .set("outside", tree.outside)
                          .set("points", tree.points)
                          .set("drawers", tree.index.find("elements")->size())
                          .set("out", args->get("out"))
                          .dump()
                          .c_str());
  return 0;
}

int runPlace(const Argv& argv) {
  auto args =
      Args::parse(argv, {"model", "cell", "density", "per-element", "layer", "seed", "out"}, {"help"});
  if (!args) return fail("neurons place: " + args.message() + "\n" + kNeuronsUsage);
  if (args->has("help")) {
    std::fputs(kNeuronsUsage, stdout);
    return 0;
  }
  if (!args->positional().empty())
    return fail("neurons place: unexpected argument '" + args->positional().front() + "'");
  for (const char* required : {"model", "cell", "out"})
    if (!args->has(required))
      return fail(std::string("neurons place: --") + required + " is required\n" + kNeuronsUsage);
  if (args->has("density") == args->has("per-element"))
    return fail("neurons place: give one of --density PER_MM3 and --per-element N");
  PlacementOptions options;
  if (args->has("density")) {
    auto d = args->number("density", 0);
    if (!d || !(*d > 0))
      return fail("neurons place: --density: expected a positive number of somata per mm^3, got " +
                  args->get("density"));
    options.density = *d;
  } else {
    char* end = nullptr;
    const std::string t = args->get("per-element");
    const long n = std::strtol(t.c_str(), &end, 10);
    if (t.empty() || *end != 0 || n < 1 || n > 1000000)
      return fail("neurons place: --per-element: expected an integer in 1..1000000, got " + t);
    options.perElement = static_cast<int>(n);
  }
  if (args->has("layer") && !parseLayer(args->get("layer"), options.w0, options.w1))
    return fail("neurons place: --layer: expected W0:W1 with 0 <= W0 < W1 <= 1, got " + args->get("layer"));
  if (args->has("seed")) {
    char* end = nullptr;
    const std::string t = args->get("seed");
    const unsigned long long s = std::strtoull(t.c_str(), &end, 10);
    if (t.empty() || *end != 0 || t[0] == '-')
      return fail("neurons place: --seed: expected a non-negative integer, got " + t);
    options.seed = s;
  }
  const std::string cellPath = args->get("cell");
  auto text = io::readTextFile(cellPath);
  if (!text) return fail("neurons place: " + text.message());
  auto cell = parseSwcCell(*text, cellPath);
  if (!cell) return fail("neurons place: " + cell.message());
  auto model = loadModel(args->get("model"));
  if (!model) return fail("neurons place: " + model.message());
  Json index =
      Json::object().set("model", args->get("model")).set("command", "place").set("template", cellPath);
  auto population = placePopulation(*model, cell->cells[0], options, fs::path(cellPath).filename().string(),
                                    std::move(index));
  if (!population) return fail("neurons place: " + population.message());
  const DrawerTree& tree = population->tree;
  if (auto s = io::writeDirectoryAtomic(args->get("out"), tree.files, "index.json"); !s)
    return fail("neurons place: " + s.message());
  std::printf("%s\n", Json::object()
                          .set("cells", static_cast<double>(population->cells))
                          .set("points", tree.points)
                          .set("volume_mm3", population->volumeMm3)
                          .set("clamped_points", population->clampedPoints)
                          .set("drawers", tree.index.find("elements")->size())
                          .set("out", args->get("out"))
                          .dump()
                          .c_str());
  return 0;
}

}  // namespace

int runNeurons(const Argv& argv) {
  if (argv.empty()) return fail(std::string("neurons: expected assign or place\n") + kNeuronsUsage);
  const std::string sub = argv.front();
  const Argv rest(argv.begin() + 1, argv.end());
  if (sub == "assign") return runAssign(rest);
  if (sub == "place") return runPlace(rest);
  if (sub == "--help" || sub == "-h") {
    std::fputs(kNeuronsUsage, stdout);
    return 0;
  }
  return fail("neurons: unknown subcommand '" + sub + "' (expected assign or place; neurons --help)");
}

}  // namespace bf::cli
