// `brainforest build`: the main job.  With no arguments it runs the pipeline
// on the default data (Colin27 + AAL from Debian's mricron-data, right
// hemisphere) and writes everything under out/:
//   out/segment/{white,pial,ribbon}.nii.gz, out/segment/segment.json
//   out/contours/{pial,white}.json     (brainforest-contours v1)
//   out/report.json                    (the whole run, stage by stage)
// Later stages (surfaces, features, patches, elements, web model) extend it.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/progress_printer.h"
#include "cli/segment_step.h"
#include "contours/contour_stack_io.h"
#include "contours/section_contours.h"
#include "io/file_io.h"

namespace bf::cli {
namespace {

const char* kBuildUsage =
    "usage: brainforest build [--t1 T1.nii.gz] [--atlas LABELS.nii.gz] [--atlas-table TABLE.txt]\n"
    "                         [--hemisphere left|right] [--atlas-shift DX,DY,DZ]\n"
    "                         [--spacing MM] [--point-spacing MM] [--out DIR] [--quiet]\n"
    "Runs segment -> contours (pial and white) and writes DIR (default out/) with report.json.\n"
    "Defaults: Colin27 ch2better + AAL (Debian mricron-data), right hemisphere, 0.7 mm coronal sections.\n";

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int runBuild(const Argv& argv) {
  auto args = Args::parse(argv, {"t1", "atlas", "atlas-table", "hemisphere", "atlas-shift", "spacing", "point-spacing", "out"},
                          {"help", "quiet"});
  if (!args) return fail("build: " + args.message() + "\n" + kBuildUsage);
  if (args->has("help")) {
    std::fputs(kBuildUsage, stdout);
    return 0;
  }
  if (!args->positional().empty()) return fail("build: unexpected argument '" + args->positional().front() + "'");
  auto request = segmentRequestFrom(*args);
  if (!request) return fail("build: " + request.message());
  ContourOptions contourOptions;
  auto spacing = args->number("spacing", contourOptions.spacing);
  if (!spacing || !(*spacing > 0)) return fail("build: --spacing must be a number > 0 (mm)");
  auto pointSpacing = args->number("point-spacing", contourOptions.pointSpacing);
  if (!pointSpacing || !(*pointSpacing > 0)) return fail("build: --point-spacing must be a number > 0 (mm)");
  contourOptions.spacing = *spacing;
  contourOptions.pointSpacing = *pointSpacing;
  const std::string out = args->get("out", "out");
  const bool quiet = args->has("quiet");

  const auto start = std::chrono::steady_clock::now();
  Json report = Json::object();
  report.set("format", "brainforest-build-report").set("version", 1);

  // Stage 1: segmentation.
  ProgressPrinter segmentPrinter("segment", quiet);
  HemisphereSegmentation solids;
  auto t0 = std::chrono::steady_clock::now();
  auto segmentation = runSegmentStep(*request, out + "/segment", segmentPrinter.progress(), &solids);
  if (!segmentation) return fail(segmentation.message());
  Json segmentJson = *segmentation;
  segmentJson.set("time_s", secondsSince(t0));
  report.set("segment", segmentJson);

  // Stage 2: contours of both solids.
  if (auto s = io::makeDirectories(out + "/contours"); !s) return fail(s.message());
  Json contoursJson = Json::object();
  for (auto [name, solid] : {std::pair<const char*, const MaskVolume*>{"pial", &solids.pial}, {"white", &solids.white}}) {
    ProgressPrinter printer(std::string("contours ") + name, quiet);
    ContourOptions options = contourOptions;
    options.name = name;
    ContourStats stats;
    auto c0 = std::chrono::steady_clock::now();
    auto stack = extractContours(*solid, options, printer.progress(), &stats);
    if (!stack) return fail(std::string("contours of the ") + name + " solid: " + stack.message());
    // Re-validate what we are about to write, with the same reader users get.
    std::string text = writeContourStack(*stack);
    if (auto check = parseContourStack(text); !check)
      return fail(std::string("contour guarantee failed for ") + name + ": " + check.message());
    const std::string path = out + "/contours/" + name + ".json";
    if (auto s = io::writeFileAtomic(path, text); !s) return fail(s.message());
    Json c = summarizeContourStack(*stack);
    c.set("path", path)
        .set("links", stack->links.size())
        .set("corrections", stats.corrections())
        .set("refits", stats.refits)
        .set("raw_fallbacks", stats.rawFallbacks)
        .set("dropped_small", stats.droppedSmall)
        .set("spacing_mm", options.spacing)
        .set("point_spacing_mm", options.pointSpacing)
        .set("time_s", secondsSince(c0));
    contoursJson.set(name, c);
  }
  report.set("contours", contoursJson);
  report.set("total_s", secondsSince(start));
  if (auto s = io::writeFileAtomic(out + "/report.json", report.dump(2) + "\n"); !s) return fail(s.message());

  Json summary = Json::object();
  summary.set("out", out).set("report", out + "/report.json").set("total_s", std::round(secondsSince(start) * 100) / 100);
  std::printf("%s\n", summary.dump().c_str());
  return 0;
}

}  // namespace bf::cli
