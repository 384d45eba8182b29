// `brainforest contours`: a solid (NIfTI mask) -> serial-section contour stack
// (contours/section_contours.h, format in docs/formats.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "cli/args.h"
#include "cli/commands.h"
#include "contours/contour_stack_io.h"
#include "contours/section_contours.h"
#include "core/json.h"
#include "io/file_io.h"
#include "io/nifti_io.h"

namespace bf::cli {
namespace {

const char* kContoursUsage =
    "usage: brainforest contours --solid MASK.nii.gz [--axis x|y|z] [--spacing MM] [--point-spacing MM]\n"
    "                            [--smoothing S] [--name NAME] [--quiet] --out STACK.json\n"
    "Cuts the solid (nonzero voxels) by planes perpendicular to the world axis (default y, coronal)\n"
    "every --spacing mm (default 0.7), extracts the 0.5 iso-line of the trilinearly interpolated mask,\n"
    "fits periodic smoothing B-splines (--smoothing: RMS deviation allowed, in sample spacings;\n"
    "default 0.15, 0 = interpolate) and resamples them every --point-spacing mm (default 0.5).\n"
    "Writes a brainforest-contours v1 stack (docs/formats.md); prints a JSON summary on stdout.\n";

// Progress on stderr every 10 %, so logs stay short.
struct ProgressLines {
  bool quiet = false;
  int decile = -1;
  static void callback(void* self, const char* stage, double fraction) {
    auto* p = static_cast<ProgressLines*>(self);
    const int d = static_cast<int>(fraction * 10);
    if (p->quiet || d <= p->decile) return;
    p->decile = d;
    std::fprintf(stderr, "[contours] %s %d%%\n", stage, d * 10);
  }
};

std::string defaultName(const std::string& solidPath) {
  std::string name = std::filesystem::path(solidPath).filename().string();
  for (const char* ext : {".nii.gz", ".nii"}) {
    const std::string e = ext;
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0) return name.substr(0, name.size() - e.size());
  }
  return name;
}

}  // namespace

int runContours(const Argv& argv) {
  auto args = Args::parse(argv, {"solid", "axis", "spacing", "point-spacing", "smoothing", "name", "out"}, {"help", "quiet"});
  if (!args) return fail("contours: " + args.message() + "\n" + kContoursUsage);
  if (args->has("help")) {
    std::fputs(kContoursUsage, stdout);
    return 0;
  }
  if (!args->positional().empty()) return fail("contours: unexpected argument '" + args->positional().front() + "'\n" + kContoursUsage);
  if (!args->has("solid")) return fail(std::string("contours: --solid MASK.nii.gz is required\n") + kContoursUsage);
  if (!args->has("out")) return fail(std::string("contours: --out STACK.json is required\n") + kContoursUsage);

  ContourOptions options;
  const std::string axis = args->get("axis", "y");
  if (axis == "x") options.axis = 0;
  else if (axis == "y") options.axis = 1;
  else if (axis == "z") options.axis = 2;
  else return fail("contours: --axis must be x, y or z (got '" + axis + "')");
  auto spacing = args->number("spacing", options.spacing);
  if (!spacing) return fail("contours: " + spacing.message());
  if (!(*spacing > 0)) return fail("contours: --spacing must be > 0 mm (got " + args->get("spacing") + ")");
  auto pointSpacing = args->number("point-spacing", options.pointSpacing);
  if (!pointSpacing) return fail("contours: " + pointSpacing.message());
  if (!(*pointSpacing > 0)) return fail("contours: --point-spacing must be > 0 mm (got " + args->get("point-spacing") + ")");
  auto smoothing = args->number("smoothing", options.relativeSmoothing);
  if (!smoothing) return fail("contours: " + smoothing.message());
  if (!(*smoothing >= 0)) return fail("contours: --smoothing must be >= 0 (got " + args->get("smoothing") + ")");
  options.spacing = *spacing;
  options.pointSpacing = *pointSpacing;
  options.relativeSmoothing = *smoothing;
  const std::string solidPath = args->get("solid"), outPath = args->get("out");
  options.name = args->get("name", defaultName(solidPath));

  const auto start = std::chrono::steady_clock::now();
  auto solid = io::readMaskVolume(solidPath);
  if (!solid) {
    const std::string& m = solid.message();
    return fail(m.rfind(solidPath, 0) == 0 ? m : solidPath + ": " + m);
  }
  ProgressLines lines;
  lines.quiet = args->has("quiet");
  ContourStats stats;
  auto stack = extractContours(*solid, options, Progress{&ProgressLines::callback, &lines}, &stats);
  if (!stack) return fail(solidPath + ": " + stack.message());
  if (Status s = io::writeFileAtomic(outPath, writeContourStack(*stack)); !s) return fail(s.message());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  Json summary = Json::object();
  summary.set("command", "contours")
      .set("out", outPath)
      .set("name", stack->name)
      .set("sections", stats.sections)
      .set("contours", stats.contours)
      .set("points", stats.points)
      .set("links", stack->links.size())
      .set("corrections", stats.corrections())
      .set("refits", stats.refits)
      .set("raw_fallbacks", stats.rawFallbacks)
      .set("dropped_small", stats.droppedSmall)
      .set("sample_spacing_mm", stats.sampleSpacing)
      .set("time_s", std::round(seconds * 1000) / 1000);
  std::printf("%s\n", summary.dump().c_str());
  return 0;
}

}  // namespace bf::cli
