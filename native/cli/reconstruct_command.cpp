// `brainforest reconstruct`: a contour stack -> a closed surface (and the
// tetrahedral solid) by Delaunay reconstruction between sections
// (reconstruct/reconstruct_from_contours.h, thesis Chapter II-C), with every
// guarantee checked before anything is written.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "cli/args.h"
#include "cli/commands.h"
#include "contours/contour_stack_io.h"
#include "core/json.h"
#include "io/file_io.h"
#include "io/mesh_writers.h"
#include "reconstruct/checked_reconstruction.h"

namespace bf::cli {
namespace {

const char* kReconstructUsage =
    "usage: brainforest reconstruct --contours STACK.json --out SURFACE.(ply|obj|surf.gii)\n"
    "                               [--solid SOLID.vtu] [--report REPORT.json] [--structure NAME]\n"
    "                               [--open-cavities] [--cut-tunnels] [--solid-topology C,G,K] [--quiet]\n"
    "Reconstructs the closed surface bounded by the contours (Delaunay tetrahedra between adjacent\n"
    "sections, Boissonnat & Geiger), checks it (closed, manifold, outward-oriented, contour\n"
    "containment, volume, topology, no self-intersection) and writes it only if every check passes;\n"
    "otherwise names the first failed guarantee and exits 1.  PLY is binary little-endian;\n"
    "--structure sets GIFTI's AnatomicalStructurePrimary (e.g. CortexRight).\n"
    "--open-cavities: the object has no cavity (a segmented ball, as `build` guarantees): where the\n"
    "slabs close one off (a thin oblique gap cut apart by the sections), sulcal channels reopen it,\n"
    "and bridges join the islands cut off the same way (thin oblique blades) to the rest.\n"
    "--cut-tunnels: the object has genus 0 (as `build`'s segmented balls): where the slabs' joins\n"
    "between the sections' regions close a cycle (a tunnel), the weakest join (smallest overlap)\n"
    "of each is cut.\n"
    "--solid-topology C,G,K: the object's components, genus and cavities, when known (build's solids are\n"
    "1,0,0): a surface with other counts fails the solid-topology guarantee and is not written.\n"
    "Prints a JSON summary on stdout; --report writes it with the guarantee details.\n";

bool endsWith(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

struct ProgressLines {
  bool quiet = false;
  std::string stage;
  int decile = -1;
  static void callback(void* self, const char* stage, double fraction) {
    auto* p = static_cast<ProgressLines*>(self);
    if (p->quiet) return;
    if (p->stage != stage) p->stage = stage, p->decile = -1;
    const int d = static_cast<int>(fraction * 10);
    if (d <= p->decile) return;
    p->decile = d;
    std::fprintf(stderr, "[reconstruct] %s %d%%\n", stage, d * 10);
  }
};

}  // namespace

int runReconstruct(const Argv& argv) {
  auto args = Args::parse(argv, {"contours", "out", "solid", "report", "structure", "solid-topology"}, {"help", "quiet", "open-cavities", "cut-tunnels"});
  if (!args) return fail("reconstruct: " + args.message() + "\n" + kReconstructUsage);
  if (args->has("help")) {
    std::fputs(kReconstructUsage, stdout);
    return 0;
  }
  if (!args->positional().empty())
    return fail("reconstruct: unexpected argument '" + args->positional().front() + "'\n" + kReconstructUsage);
  if (!args->has("contours")) return fail(std::string("reconstruct: --contours STACK.json is required\n") + kReconstructUsage);
  if (!args->has("out")) return fail(std::string("reconstruct: --out SURFACE.ply|.obj|.surf.gii is required\n") + kReconstructUsage);
  const std::string stackPath = args->get("contours"), outPath = args->get("out");
  const std::string solidPath = args->get("solid"), reportPath = args->get("report");
  if (!endsWith(outPath, ".ply") && !endsWith(outPath, ".obj") && !endsWith(outPath, ".gii"))
    return fail("reconstruct: --out " + outPath + ": unknown surface format (expected .ply, .obj or .surf.gii)");
  if (args->has("solid") && !endsWith(solidPath, ".vtu"))
    return fail("reconstruct: --solid " + solidPath + ": the solid is written as VTK XML (.vtu)");

  std::optional<SolidTopology> expected;
  if (args->has("solid-topology")) {
    const std::string t = args->get("solid-topology");
    int c = -1, g = -1, k = -1;
    char tail = 0;
    if (std::sscanf(t.c_str(), "%d,%d,%d%c", &c, &g, &k, &tail) != 3 || c < 1 || g < 0 || k < 0)
      return fail("reconstruct: --solid-topology " + t +
                  ": expected COMPONENTS,GENUS,CAVITIES (e.g. 1,0,0; components >= 1, the others >= 0)");
    expected = SolidTopology{c, g, k};
  }

  const auto start = std::chrono::steady_clock::now();
  auto text = io::readTextFile(stackPath);
  if (!text) {
    const std::string& m = text.message();
    return fail(m.rfind(stackPath, 0) == 0 ? m : stackPath + ": " + m);
  }
  auto stack = parseContourStack(*text);
  if (!stack) return fail(stackPath + ": " + stack.message());

  ProgressLines lines;
  lines.quiet = args->has("quiet");
  ReconstructionOptions options;
  options.openCavities = args->has("open-cavities");
  options.cutTunnels = args->has("cut-tunnels");
  options.expectedTopology = expected;
  auto checked = reconstructAndCheck(*stack, options, Progress{&ProgressLines::callback, &lines});
  if (!checked) return fail(stackPath + ": " + checked.message());
  const SurfaceGuarantees& g = checked->guarantees;

  Json summary = checked->toJson();
  summary.set("command", "reconstruct").set("contours", stackPath).set("out", outPath).set("name", stack->name);
  if (args->has("solid")) summary.set("solid", solidPath);
  const std::string failed = g.firstFailure();
  if (!failed.empty()) {
    // Nothing but the report: a surface that breaks a guarantee is not an output.
    if (args->has("report")) (void)io::writeFileAtomic(reportPath, summary.dump(2) + "\n");
    return fail(stackPath + ": guarantee not met: " + failed + " (" + g.failureDetail() + "); no surface written");
  }

  const auto& rec = checked->reconstruction;
  const std::string structure = args->get("structure");
  Status written = io::writeSurfaceByExtension(outPath, rec.surface, structure);
  if (!written) return fail(written.message());
  if (args->has("solid"))
    if (Status s = io::writeVtu(solidPath, rec.solid); !s) return fail(s.message());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.set("time_s", std::round(seconds * 1000) / 1000);
  if (args->has("report"))
    if (Status s = io::writeFileAtomic(reportPath, summary.dump(2) + "\n"); !s) return fail(s.message());
  Json brief = Json::object();
  for (const char* key : {"command", "out", "name", "vertices", "triangles", "tetrahedra", "components", "genus",
                          "area_mm2", "volume_mm3", "steiner_points", "internal_points", "time_s"})
    if (const Json* v = summary.find(key)) brief.set(key, *v);
  brief.set("guarantees_met", true);
  std::printf("%s\n", brief.dump().c_str());
  return 0;
}

}  // namespace bf::cli
