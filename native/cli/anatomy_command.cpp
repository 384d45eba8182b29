// `brainforest anatomy`: the anatomy stage (native/anatomy/anatomy_stage.h) on
// a pial and a white surface of one hemisphere and an atlas: lobes, gyri
// bounded by sulcal fundi, the non-neocortex left out, lines of symmetry,
// ribs and columns (docs/formats.md "Gyral anatomy").  A JSON summary goes to
// stdout, progress to stderr; on any error nothing is written.
#include <chrono>
#include <cstdio>
#include <string>

#include "anatomy/anatomy_stage.h"
#include "cli/args.h"
#include "cli/commands.h"
#include "cli/progress_printer.h"
#include "core/parallel.h"
#include "io/file_io.h"
#include "io/mesh_reader.h"
#include "io/nifti_io.h"

namespace bf::cli {
namespace {

const char* kAnatomyUsage =
    "usage: brainforest anatomy --pial PIAL --white WHITE --atlas ATLAS.nii.gz --atlas-table TABLE\n"
    "                           [--atlas-shift DX,DY,DZ] [--hemisphere left|right] [--columns offset|laplace]\n"
    "                           --out DIR [--quiet]\n"
    "Divides both cortical surfaces of one hemisphere (closed PLY, OBJ or GIFTI surfaces, the white inside the\n"
    "pial) into lobes and gyri: atlas labels (AAL codes: thousands digit = lobe group) as seeds, borders moved onto\n"
    "the sulcal fundi, the non-neocortex (medial wall, deep grey, hippocampus, amygdala) left out, every gyrus a\n"
    "disk, its line of symmetry and ribs, and a column from each vertex of either surface to the other. Writes\n"
    "DIR/{pial,white}.surf.gii, {pial,white}.gyri.label.gii, {white,pial}.columns.func.gii and anatomy.json.\n"
    "--atlas-shift: added to surface coordinates to look the atlas up (mm; default 0).\n"
    "--columns: laplace (default): PIAL itself, with Laplace streamlines as columns; offset: the pial surface\n"
    "  written is the white pushed outward along straight columns, their length read from PIAL and stopped at\n"
    "  the midline of fused sulci (the input kept as pial.input.surf.gii).\n";

Result<Eigen::Vector3d> parseShift(const std::string& text) {
  Eigen::Vector3d shift;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &shift.x(), &shift.y(), &shift.z(), &tail) != 3 ||
      !shift.allFinite())
    return Result<Eigen::Vector3d>::fail("--atlas-shift must be DX,DY,DZ in mm, got '" + text + "'");
  return shift;
}

}  // namespace

int runAnatomy(const Argv& argv) {
  auto args = Args::parse(argv, {"pial", "white", "atlas", "atlas-table", "atlas-shift", "hemisphere", "columns", "out"},
                          {"help", "quiet"});
  if (!args) return fail("anatomy: " + args.message() + "\n" + kAnatomyUsage);
  if (args->has("help")) {
    std::fputs(kAnatomyUsage, stdout);
    return 0;
  }
  if (!args->positional().empty()) return fail("anatomy: unexpected argument '" + args->positional().front() + "'");
  for (const char* required : {"pial", "white", "atlas", "atlas-table", "out"})
    if (!args->has(required)) return fail(std::string("anatomy: --") + required + " is required\n" + kAnatomyUsage);
  AnatomyInputs in;
  in.pialPath = args->get("pial");
  in.whitePath = args->get("white");
  in.atlasPath = args->get("atlas");
  in.tablePath = args->get("atlas-table");
  const std::string hemisphere = args->get("hemisphere", "right");
  if (hemisphere != "left" && hemisphere != "right")
    return fail("anatomy: --hemisphere must be left or right, got '" + hemisphere + "'");
  in.rightHemisphere = hemisphere == "right";
  if (args->has("atlas-shift")) {
    auto shift = parseShift(args->get("atlas-shift"));
    if (!shift) return fail("anatomy: " + shift.message());
    in.atlasShift = *shift;
  }
  AnatomyOptions options;
  const std::string columns = args->get("columns", "laplace");
  if (columns != "offset" && columns != "laplace")
    return fail("anatomy: --columns must be offset or laplace, got '" + columns + "'");
  options.columns = columns == "offset" ? AnatomyOptions::Columns::offset : AnatomyOptions::Columns::laplace;
  const auto readStart = std::chrono::steady_clock::now();
  auto seconds = [](std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
  };
  // The two surfaces at once, unless one is GIFTI (libgiftiio keeps global state).
  Result<TriangleMesh> pial = Result<TriangleMesh>::fail("not read"), white = pial;
  auto isGifti = [](const std::string& path) { return path.size() >= 4 && path.compare(path.size() - 4, 4, ".gii") == 0; };
  if (isGifti(in.pialPath) || isGifti(in.whitePath)) {
    pial = io::readMesh(in.pialPath);
    white = io::readMesh(in.whitePath);
  } else {
    parallelInvoke({[&] { pial = io::readMesh(in.pialPath); }, [&] { white = io::readMesh(in.whitePath); }});
  }
  if (!pial) return fail(pial.message());
  if (!white) return fail(white.message());
  auto atlas = io::readLabelVolume(in.atlasPath);
  if (!atlas) return fail(atlas.message());
  auto tableText = io::readTextFile(in.tablePath);
  if (!tableText) return fail(tableText.message());
  auto table = parseLabelTable(*tableText);
  if (!table) return fail(in.tablePath + ": " + table.message());
  in.pial = std::move(*pial);
  in.white = std::move(*white);
  in.atlas = std::move(*atlas);
  in.table = std::move(*table);

  const double readSeconds = seconds(readStart);
  ProgressPrinter printer("anatomy", args->has("quiet"));
  auto result = computeAnatomy(in, options, printer.progress());
  if (!result) return fail(result.message());
  const std::string out = args->get("out");
  const auto writeStart = std::chrono::steady_clock::now();
  if (auto s = writeAnatomy(out, in, *result); !s) return fail(s.message());
  Json summary = result->report;
  // The stage's steps and, around them, reading the inputs and writing the outputs (tools/bench/anatomy.py).
  if (Json* steps = summary.find("steps_s")) steps->set("read_s", readSeconds).set("write_s", seconds(writeStart));
  summary.set("out", out);
  std::printf("%s\n", summary.dump().c_str());
  return 0;
}

}  // namespace bf::cli
