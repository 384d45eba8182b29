// `brainforest inspect FILE`: a JSON summary of any BrainForest file.  The
// kind is detected from the content (the "format" key of JSON files); each
// kind has its own summarizer, so adding one is adding a row to kKinds.
#include <cmath>
#include <cstdio>
#include <string>

#include "cli/args.h"
#include "cli/commands.h"
#include "contours/contour_stack_io.h"
#include "core/json.h"
#include "io/file_io.h"
#include "io/nifti_io.h"

namespace bf::cli {
namespace {

const char* kInspectUsage =
    "usage: brainforest inspect FILE\n"
    "Validates FILE and prints a one-line JSON summary of it on stdout.\n"
    "Known kinds: contour stacks (brainforest-contours v1), build reports (brainforest-build-report v1),\n"
    "NIfTI-1 volumes (.nii, .nii.gz).\n";

Result<Json> inspectContours(const std::string& text) {
  auto stack = parseContourStack(text);
  if (!stack) return Result<Json>::failFrom(stack);
  return summarizeContourStack(*stack);
}

// A build report: the headline numbers of each stage.
Result<Json> inspectBuildReport(const std::string& text) {
  auto json = parseJson(text);
  if (!json) return Result<Json>::failFrom(json);
  Json summary = Json::object();
  summary.set("kind", "build-report");
  const Json* seg = json->find("segment");
  if (!seg || !seg->isObject()) return Result<Json>::fail("missing \"segment\"");
  for (const char* solid : {"white", "pial"}) {
    const Json* s = seg->find(solid);
    if (!s || !s->find("genus") || !s->find("volume_ml")) return Result<Json>::fail(std::string("segment.") + solid + " is incomplete");
    Json j = Json::object();
    j.set("volume_ml", *s->find("volume_ml")).set("genus", *s->find("genus"));
    summary.set(std::string(solid) + "_solid", j);
  }
  if (const Json* t = seg->find("thickness"); t && t->find("median_mm")) summary.set("thickness_median_mm", *t->find("median_mm"));
  if (const Json* c = json->find("contours"); c && c->isObject())
    for (const auto& [name, stack] : c->asObject())
      if (stack.find("sections")) summary.set(name + "_sections", *stack.find("sections"));
  if (const Json* t = json->find("total_s")) summary.set("total_s", *t);
  return summary;
}

bool isNiftiPath(const std::string& path) {
  auto ends = [&](const std::string& e) { return path.size() > e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0; };
  return ends(".nii") || ends(".nii.gz");
}

// A NIfTI volume: grid, world frame, value range, nonzero count.
Result<Json> inspectVolume(const std::string& path) {
  auto vol = io::readScalarVolume(path);
  if (!vol) return Result<Json>::failFrom(vol);
  double lo = INFINITY, hi = -INFINITY;
  int64_t nonzero = 0;
  for (float v : vol->data) {
    lo = std::min<double>(lo, v);
    hi = std::max<double>(hi, v);
    nonzero += v != 0;
  }
  Eigen::Vector3d bmin = Eigen::Vector3d::Constant(INFINITY), bmax = -bmin;
  for (int c = 0; c < 8; ++c) {
    Eigen::Vector3d w = vol->worldOf((c & 1) ? vol->dims[0] - 1 : 0, (c & 2) ? vol->dims[1] - 1 : 0, (c & 4) ? vol->dims[2] - 1 : 0);
    bmin = bmin.cwiseMin(w);
    bmax = bmax.cwiseMax(w);
  }
  Eigen::Vector3d h = vol->spacing();
  Json affine = Json::array();
  for (int r = 0; r < 4; ++r) {
    Json row = Json::array();
    for (int c = 0; c < 4; ++c) row.push(vol->voxelToWorld(r, c));
    affine.push(row);
  }
  Json summary = Json::object();
  summary.set("kind", "volume")
      .set("dims", Json::numbers(vol->dims.begin(), vol->dims.end()))
      .set("spacing_mm", Json::numbers(h.data(), h.data() + 3))
      .set("voxel_to_world", affine)
      .set("bbox", Json(Json::Array{Json::numbers(bmin.data(), bmin.data() + 3), Json::numbers(bmax.data(), bmax.data() + 3)}))
      .set("min", lo)
      .set("max", hi)
      .set("nonzero_voxels", nonzero)
      .set("nonzero_volume_ml", nonzero * vol->voxelVolume() / 1000.0);
  return summary;
}

struct Kind {
  const char* format;  // value of the "format" key
  Result<Json> (*summarize)(const std::string& text);
};

const Kind kKinds[] = {
    {"brainforest-contours", inspectContours},
    {"brainforest-build-report", inspectBuildReport},
};

}  // namespace

int runInspect(const Argv& argv) {
  auto args = Args::parse(argv, {}, {"help"});
  if (!args) return fail("inspect: " + args.message() + "\n" + kInspectUsage);
  if (args->has("help")) {
    std::fputs(kInspectUsage, stdout);
    return 0;
  }
  if (args->positional().size() != 1) return fail(std::string("inspect: expected one FILE\n") + kInspectUsage);
  const std::string path = args->positional().front();
  if (isNiftiPath(path)) {
    auto summary = inspectVolume(path);
    if (!summary) return fail(summary.message());
    std::printf("%s\n", summary->dump().c_str());
    return 0;
  }
  auto text = io::readTextFile(path);
  if (!text) return fail(text.message());

  auto json = parseJson(*text);
  if (!json) return fail(path + ": not JSON: " + json.message());
  const Json* format = json->isObject() ? json->find("format") : nullptr;
  if (!format || !format->isString()) return fail(path + ": unknown kind of file (no \"format\" key)");
  for (const Kind& kind : kKinds) {
    if (format->asString() != kind.format) continue;
    auto summary = kind.summarize(*text);
    if (!summary) return fail(path + ": " + summary.message());
    std::printf("%s\n", summary->dump().c_str());
    return 0;
  }
  return fail(path + ": unknown format \"" + format->asString() + "\"");
}

}  // namespace bf::cli
