// `brainforest segment`: one hemisphere of a brain-extracted T1 MRI into white
// and pial solids (NIfTI) and a JSON report (volume/hemisphere_segmentation.h).
#include <chrono>
#include <cstdio>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/default_data.h"
#include "cli/progress_printer.h"
#include "cli/segment_step.h"
#include "io/file_io.h"

namespace bf::cli {

static const char* kSegmentUsage =
    "usage: brainforest segment [--t1 T1.nii.gz] [--atlas LABELS.nii.gz] [--atlas-table TABLE.txt]\n"
    "                           [--hemisphere left|right] [--atlas-shift DX,DY,DZ] --out DIR\n"
    "Defaults: Colin27 ch2better + AAL from Debian's mricron-data, right hemisphere.\n"
    "Writes DIR/white.nii.gz, DIR/pial.nii.gz, DIR/ribbon.nii.gz and DIR/segment.json.\n";

int runSegment(const Argv& argv) {
  auto args = Args::parse(argv, {"t1", "atlas", "atlas-table", "hemisphere", "atlas-shift", "out"}, {"help", "quiet"});
  if (!args) return fail("segment: " + args.message() + "\n" + kSegmentUsage);
  if (args->has("help")) {
    std::fputs(kSegmentUsage, stdout);
    return 0;
  }
  if (!args->has("out")) return fail(std::string("segment: --out DIR is required\n") + kSegmentUsage);
  auto request = segmentRequestFrom(*args);
  if (!request) return fail("segment: " + request.message());
  ProgressPrinter printer("segment", args->has("quiet"));
  auto result = runSegmentStep(*request, args->get("out"), printer.progress());
  if (!result) return fail(result.message());
  std::printf("%s\n", result->dump().c_str());
  return 0;
}

}  // namespace bf::cli
