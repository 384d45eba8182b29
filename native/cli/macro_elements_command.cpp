// `brainforest macro-elements`: the macro-element stage
// (native/macro/macro_element_stage.h) on an anatomy folder: the conforming
// quadrilateral layout of the neocortex, a smoothing bicubic patch per
// element on each surface, blended GC1, reparameterized along the principal
// directions and paired white to pial (docs/formats.md "Macro elements").
// A JSON summary goes to stdout, progress to stderr; on any error nothing is
// written.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/progress_printer.h"
#include "io/file_io.h"
#include "macro/anatomy_folder.h"
#include "macro/macro_element_stage.h"

namespace bf::cli {
namespace {

const char* kMacroElementsUsage =
    "usage: brainforest macro-elements --anatomy DIR [--relative-smoothing S'] --out DIR2 [--quiet]\n"
    "Divides the neocortex of the anatomy folder DIR (written by `brainforest anatomy`) into quadrilateral macro\n"
    "elements bounded by sulcal boundaries, lines of symmetry and ribs, with no T-junction; fits each on both\n"
    "surfaces by a smoothing bicubic tensor spline (S = S' x area, default S' = 0.01), blends neighbours GC1,\n"
    "reparameterizes each along the principal curvature directions and pairs white and pial elements through the\n"
    "columns. Writes DIR2/{white,pial}.surf.gii, {white,pial}.macro_elements.label.gii, {white,pial}.uv.func.gii\n"
    "and macro_elements.json.\n"
    "--grids DIR3: also writes each element's first white fitting grid as DIR3/ME.grid.json (GRID.json with the\n"
    "S used as \"smoothing\"), for fitting the same data with another implementation (tools/bench).\n";

}  // namespace

int runMacroElements(const Argv& argv) {
  auto args = Args::parse(argv, {"anatomy", "relative-smoothing", "out", "grids"}, {"help", "quiet"});
  if (!args) return fail("macro-elements: " + args.message() + "\n" + kMacroElementsUsage);
  if (args->has("help")) {
    std::fputs(kMacroElementsUsage, stdout);
    return 0;
  }
  if (!args->positional().empty())
    return fail("macro-elements: unexpected argument '" + args->positional().front() + "'");
  for (const char* required : {"anatomy", "out"})
    if (!args->has(required))
      return fail(std::string("macro-elements: --") + required + " is required\n" + kMacroElementsUsage);
  MacroElementOptions options;
  if (args->has("relative-smoothing")) {
    const std::string text = args->get("relative-smoothing");
    char* end = nullptr;
    const double s = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != 0 || !std::isfinite(s) || !(s > 0))
      return fail("macro-elements: --relative-smoothing: expected a number > 0, got " + text);
    options.relativeSmoothing = s;
  }
  options.keepGrids = args->has("grids");
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  auto folder = readAnatomyFolder(args->get("anatomy"));
  const double readSeconds = seconds(t0);
  if (!folder) return fail("macro-elements: " + folder.message());
  ProgressPrinter printer("macro-elements", args->has("quiet"));
  auto result = runMacroElements(*folder, options, printer.progress());
  if (!result) return fail("macro-elements: " + result.message());
  const std::string out = args->get("out");
  const auto t1 = std::chrono::steady_clock::now();
  if (auto s = writeMacroElements(out, *folder, *result); !s) return fail("macro-elements: " + s.message());
  const double writeSeconds = seconds(t1);
  if (options.keepGrids) {
    const std::string dir = args->get("grids");
    if (auto s = io::makeDirectories(dir); !s) return fail("macro-elements: " + s.message());
    for (size_t k = 0; k < result->grids.size(); ++k) {
      const ElementGrid& g = result->grids[k];
      Json values = Json::array();
      for (size_t i = 0; i < g.u.size(); ++i) {
        Json row = Json::array();
        for (size_t j = 0; j < g.v.size(); ++j) row.push(Json::numbers(&g.values[(i * g.v.size() + j) * 3], &g.values[(i * g.v.size() + j) * 3] + 3));
        values.push(row);
      }
      Json grid = Json::object();
      grid.set("u", Json::numbers(g.u.begin(), g.u.end())).set("v", Json::numbers(g.v.begin(), g.v.end())).set("values", values).set("smoothing", g.smoothing);
      if (auto s = io::writeFileAtomic(dir + "/" + std::to_string(k + 1) + ".grid.json", grid.dump()); !s)
        return fail("macro-elements: " + s.message());
    }
  }
  Json summary = Json::object();
  summary.set("layout", result->layout);
  if (const Json* report = result->json.find("report")) summary.set("report", *report);
  summary.set("read_s", readSeconds).set("write_s", writeSeconds).set("out", out);
  std::printf("%s\n", summary.dump().c_str());
  return 0;
}

}  // namespace bf::cli
