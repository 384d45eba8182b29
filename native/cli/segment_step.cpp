// Reading, segmenting and writing for the segmentation step (segment_step.h).
#include "cli/segment_step.h"

#include <chrono>
#include <cstdio>
#include <sstream>

#include "cli/default_data.h"
#include "core/report_timings.h"
#include "io/file_io.h"
#include "io/nifti_io.h"

namespace bf::cli {

Result<SegmentRequest> segmentRequestFrom(const Args& args) {
  SegmentRequest r;
  r.t1 = args.get("t1", kDefaultT1);
  r.atlas = args.get("atlas", kDefaultAtlas);
  r.atlasTable = args.get("atlas-table", kDefaultAtlasTable);
  std::string hemi = args.get("hemisphere", "right");
  if (hemi == "right") r.options.hemisphere = Hemisphere::Right;
  else if (hemi == "left") r.options.hemisphere = Hemisphere::Left;
  else return Result<SegmentRequest>::fail("--hemisphere must be left or right, not '" + hemi + "'");
  if (args.has("atlas-shift")) {
    std::string s = args.get("atlas-shift");
    for (char& c : s) if (c == ',') c = ' ';
    std::istringstream in(s);
    double x, y, z;
    std::string rest;
    if (!(in >> x >> y >> z) || (in >> rest))
      return Result<SegmentRequest>::fail("--atlas-shift must be DX,DY,DZ in mm, not '" + args.get("atlas-shift") + "'");
    r.options.atlasShift = Eigen::Vector3d(x, y, z);
  } else if (r.t1 == kDefaultT1 && r.atlas == kDefaultAtlas) {
    r.options.atlasShift = defaultAtlasShift();
  }
  return r;
}

Result<Json> runSegmentStep(const SegmentRequest& request, const std::string& outDir, const Progress& progress,
                            HemisphereSegmentation* solids) {
  using Fail = Result<Json>;
  auto start = std::chrono::steady_clock::now();
  auto t1 = io::readScalarVolume(request.t1);
  if (!t1) return Fail::fail(t1.message());
  auto atlas = io::readLabelVolume(request.atlas);
  if (!atlas) return Fail::fail(atlas.message());
  auto tableText = io::readTextFile(request.atlasTable);
  if (!tableText) return Fail::fail(tableText.message());
  auto table = parseLabelTable(*tableText);
  if (!table) return Fail::fail(request.atlasTable + ": " + table.message());
  double readSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  auto seg = segmentHemisphere(*t1, *atlas, *table, request.options, progress);
  if (!seg) return Fail::fail(request.t1 + ": " + seg.message());
  // Not a failure, but the user must know: quiet silences progress, not this.
  if (const Json* infra = seg->report.find("infratentorial"))
    if (const Json* warning = infra->find("warning"))
      std::fprintf(stderr, "brainforest: warning: %s: %s\n", request.atlasTable.c_str(), warning->asString().c_str());
  // The construction guarantees balls; the independent check must agree
  // before anything is written.
  for (const char* solid : {"white", "pial"}) {
    const Json* j = seg->report.find(solid);
    const Json* ball = j ? j->find("is_ball") : nullptr;
    if (!ball || !ball->asBool())
      return Fail::fail(std::string("segmentation guarantee failed: the ") + solid +
                        " solid is not a topological ball (one component, no cavity, genus 0): " + j->dump());
  }

  if (auto s = io::makeDirectories(outDir); !s) return Fail::fail(s.message());
  progress.report("writing", 0.0);
  Json inputs = Json::object();
  inputs.set("t1", request.t1);
  inputs.set("atlas", request.atlas);
  inputs.set("atlas_table", request.atlasTable);
  seg->report.set("inputs", inputs);
  seg->report.set("read_s", readSeconds);
  Json outputs = Json::object();
  for (auto [name, vol] : {std::pair<const char*, const MaskVolume*>{"white", &seg->white}, {"pial", &seg->pial},
                           {"ribbon", &seg->ribbon}}) {
    std::string path = outDir + "/" + name + ".nii.gz";
    if (auto s = io::writeMaskVolume(path, *vol); !s) return Fail::fail(s.message());
    outputs.set(name, path);
  }
  seg->report.set("outputs", outputs);
  if (auto s = io::writeFileAtomic(outDir + "/segment.json", withoutTimings(seg->report).dump(2) + "\n"); !s)
    return Fail::fail(s.message());
  Json report = seg->report;
  if (solids) *solids = std::move(*seg);
  return report;
}

}  // namespace bf::cli
