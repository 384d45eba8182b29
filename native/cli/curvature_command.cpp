// `brainforest curvature`: the feature stage of thesis Chapter III on a
// triangle mesh (shared/features/surface_features.h): principal curvatures
// and directions (Hamann's osculating paraboloid), shape metrics,
// extremality, topological regions and extremal points, written as CSV, PLY
// with vertex properties, a GIFTI metric file, or a Draco-compressed glTF
// binary for the viewer (docs/formats.md "Curvature outputs", "Surface glb").
// A JSON summary goes to stdout, progress to stderr.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/progress_printer.h"
#include "core/json.h"
#include "features/surface_features.h"
#include "io/file_io.h"
#include "io/gifti_io.h"
#include "io/gltf_writer.h"
#include "io/mesh_reader.h"
#include "io/mesh_writers.h"
#include "io/ply_io.h"

namespace bf::cli {
namespace {

const char* kCurvatureUsage =
    "usage: brainforest curvature --mesh IN.(ply|obj|surf.gii) [--rings K | --radius R] --out OUT.(csv|ply|func.gii|glb)\n"
    "                             [--name NAME] [--flatness T] [--normals angle|area] [--refine graph|refit|none]\n"
    "                             [--order 2|3|4] [--fit interpolate|approximate|auto]\n"
    "                             [--smooth ITER] [--smoothed-mesh SMOOTH.ply] [--extremal-points POINTS.csv]\n"
    "                             [--gyri LABELS.label.gii] [--quiet]\n"
    "Principal curvatures by Hamann's osculating paraboloid over K-ring neighbourhoods (K = 1..4)\n"
    "or the vertices within R mm (default 2), shape metrics, extremality, topological regions\n"
    "(Table 1; plain below curvedness T 1/mm, default 0.25 x median curvedness) and crest/valley points.\n"
    "Curvatures are 1/mm, positive where the surface bends away from the outward normal (gyral crowns).\n"
    ".glb: Draco-compressed glTF with the metrics as vertex attributes; NAME names its node and mesh\n"
    "(default: the input file name without its extension); --gyri adds the vertices' gyrus ids (the keys of\n"
    "`brainforest anatomy`'s *.gyri.label.gii for this mesh) as _GYRUS_ID.\n"
    "--order 3|4 adds cubic (and quartic) terms to the paraboloid (default 2): more accurate on smooth,\n"
    "noise-free meshes, where a vertex has >= 9 / 14 neighbours (others fall back to a lower order),\n"
    "less accurate on noisy ones.\n"
    "--fit interpolate passes the fit through the vertex (Hamann; the default with --order); approximate adds\n"
    "a constant term, the vertex one data point (order 2 only): more accurate with noise; auto (default)\n"
    "fits both order 4 interpolating and order 2 approximating and keeps the one whose mean curvature is the\n"
    "smoother (leave --order out).\n"
    "Scale: by default, as build, the features of the folds rather than of the 0.7 mm terraces of a\n"
    "section-based reconstruction: a Taubin-smoothed copy (--smooth 100) and --radius 2. --smooth ITER sets\n"
    "the lambda|mu pairs (0..1000; 0: the input itself), --rings K or --radius R the neighbourhood; every\n"
    "output still indexes (and the CSV / glb positions are) the input's vertices. The raw 2-ring fit of the\n"
    "thesis: --smooth 0 --rings 2.\n"
    "--smoothed-mesh writes the smoothed copy (.ply, .obj or .surf.gii).\n";

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

enum class OutFormat { kCsv, kPly, kGifti, kGlb, kUnknown };

OutFormat outFormat(const std::string& path) {
  if (endsWith(path, ".csv")) return OutFormat::kCsv;
  if (endsWith(path, ".ply")) return OutFormat::kPly;
  if (endsWith(path, ".func.gii") || endsWith(path, ".shape.gii")) return OutFormat::kGifti;
  if (endsWith(path, ".glb")) return OutFormat::kGlb;
  return OutFormat::kUnknown;
}

// The per-vertex outputs in file order (PLY properties, GIFTI maps).
std::vector<io::NamedVertexArray> vertexArrays(const SurfaceFeatures& f) {
  const auto& pc = f.curvatures;
  const size_t n = pc.k1.size();
  std::vector<io::NamedVertexArray> a = {
      {"k1", pc.k1},
      {"k2", pc.k2},
      {"mean", f.metrics.mean},
      {"gauss", f.metrics.gauss},
      {"curvedness", f.metrics.curvedness},
      {"shape_index", f.metrics.shapeIndex},
      {"e_max", f.extremality.eMax},
      {"e_min", f.extremality.eMin},
      {"angle_deficit", f.angleDeficit},
      {"region", std::vector<double>(f.regions.vertexType.begin(), f.regions.vertexType.end()), true},
      {"region_id", std::vector<double>(f.regions.vertexRegion.begin(), f.regions.vertexRegion.end()), true},
  };
  const char* names[6] = {"d1x", "d1y", "d1z", "d2x", "d2y", "d2z"};
  for (int c = 0; c < 6; ++c) {
    io::NamedVertexArray d{names[c], std::vector<double>(n), false};
    const auto& src = c < 3 ? pc.direction1 : pc.direction2;
    for (size_t v = 0; v < n; ++v) d.values[v] = src[3 * v + c % 3];
    a.push_back(std::move(d));
  }
  return a;
}

// The input's file name without directory and mesh extension: "lh.pial" for /d/lh.pial.surf.gii.
std::string surfaceNameOf(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  for (const char* ext : {".surf.gii", ".gii", ".ply", ".obj"})
    if (endsWith(name, ext) && name.size() > std::string(ext).size()) return name.substr(0, name.size() - std::string(ext).size());
  return name;
}

std::string csvTable(const TriangleMesh& mesh, const SurfaceFeatures& f, const NeighbourhoodOptions& neighbourhood) {
  const auto& pc = f.curvatures;
  // The scale of the features, as the glb's extras say it, on one '#' line (pandas: comment='#').
  std::string out = "# smoothing: ";
  out += f.smoothing.iterations > 0 ? "taubin iterations " + std::to_string(f.smoothing.iterations) + " lambda " +
                                          Json(f.smoothing.lambda).dump() + " mu " + Json(f.smoothing.mu).dump()
                                    : std::string("none");
  out += neighbourhood.radius > 0 ? "; radius_mm " + Json(neighbourhood.radius).dump()
                                  : "; rings " + std::to_string(neighbourhood.rings);
  out += "\n";
  out += "x,y,z,k1,k2,mean,gauss,curvedness,shape_index,e_max,e_min,region,d1x,d1y,d1z,d2x,d2y,d2z\n";
  out.reserve(out.size() + mesh.vertices.size() * 380);
  char buf[640];
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const auto& p = mesh.vertices[v];
    std::snprintf(buf, sizeof buf,
                  "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", p.x(),
                  p.y(), p.z(), pc.k1[v], pc.k2[v], f.metrics.mean[v], f.metrics.gauss[v], f.metrics.curvedness[v],
                  f.metrics.shapeIndex[v], f.extremality.eMax[v], f.extremality.eMin[v],
                  static_cast<int>(f.regions.vertexType[v]), pc.direction1[3 * v], pc.direction1[3 * v + 1],
                  pc.direction1[3 * v + 2], pc.direction2[3 * v], pc.direction2[3 * v + 1], pc.direction2[3 * v + 2]);
    out += buf;
  }
  return out;
}

std::string extremalCsv(const SurfaceFeatures& f) {
  const auto& e = f.extremalPoints;
  std::string out = "x,y,z,kind,vertex,region,curvature\n";
  char buf[256];
  for (size_t i = 0; i < e.vertex.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%s,%d,%d,%.17g\n", e.position[3 * i], e.position[3 * i + 1],
                  e.position[3 * i + 2], e.kind[i] == static_cast<std::uint8_t>(ExtremalKind::kCrest) ? "crest" : "valley",
                  e.vertex[i], e.region[i], e.curvature[i]);
    out += buf;
  }
  return out;
}

}  // namespace

int runCurvature(const Argv& argv) {
  auto args = Args::parse(argv, {"mesh", "out", "name", "rings", "radius", "flatness", "normals", "refine", "order", "fit", "extremal-points", "smooth", "smoothed-mesh", "gyri"},
                          {"help", "quiet"});
  if (!args) return fail("curvature: " + args.message() + "\n" + kCurvatureUsage);
  if (args->has("help")) {
    std::fputs(kCurvatureUsage, stdout);
    return 0;
  }
  if (!args->positional().empty())
    return fail("curvature: unexpected argument '" + args->positional().front() + "'\n" + kCurvatureUsage);
  if (!args->has("mesh")) return fail(std::string("curvature: --mesh IN is required\n") + kCurvatureUsage);
  if (!args->has("out")) return fail(std::string("curvature: --out OUT is required\n") + kCurvatureUsage);
  const std::string meshPath = args->get("mesh"), outPath = args->get("out");
  const OutFormat format = outFormat(outPath);
  if (format == OutFormat::kUnknown)
    return fail("curvature: --out " + outPath + ": unknown output format (expected .csv, .ply, .func.gii or .glb)");
  const std::string surfaceName = args->has("name") ? args->get("name") : surfaceNameOf(meshPath);
  if (surfaceName.empty()) return fail("curvature: --name must not be empty");

  SurfaceFeatureOptions options = millimetreScaleFeatureOptions();
  if (args->has("rings") && args->has("radius")) return fail("curvature: give --rings or --radius, not both");
  if (args->has("rings")) {
    auto rings = args->number("rings", 2);
    if (!rings) return fail("curvature: " + rings.message());
    if (*rings != std::floor(*rings) || *rings < 1 || *rings > 4)
      return fail("curvature: --rings must be 1, 2, 3 or 4 (got " + args->get("rings") + ")");
    options.curvature.neighbourhood.rings = static_cast<int>(*rings);
    options.curvature.neighbourhood.radius = 0;
  }
  if (args->has("radius")) {
    auto radius = args->number("radius", 0);
    if (!radius) return fail("curvature: " + radius.message());
    if (!(*radius > 0)) return fail("curvature: --radius must be > 0 mm (got " + args->get("radius") + ")");
    options.curvature.neighbourhood.radius = *radius;
  }
  if (args->has("flatness")) {
    auto flatness = args->number("flatness", 0);
    if (!flatness) return fail("curvature: " + flatness.message());
    if (!(*flatness > 0)) return fail("curvature: --flatness must be > 0 1/mm (got " + args->get("flatness") + ")");
    options.regions.flatness = *flatness;
  }
  const std::string normals = args->get("normals", "angle");
  if (normals == "angle") options.curvature.normalWeighting = NormalWeighting::kAngle;
  else if (normals == "area") options.curvature.normalWeighting = NormalWeighting::kArea;
  else return fail("curvature: --normals must be angle or area (got '" + normals + "')");
  const std::string refine = args->get("refine", "graph");
  if (refine == "graph") options.curvature.normalRefinement = NormalRefinement::kGraph;
  else if (refine == "refit") options.curvature.normalRefinement = NormalRefinement::kRefit;
  else if (refine == "none") options.curvature.normalRefinement = NormalRefinement::kNone;
  else return fail("curvature: --refine must be graph, refit or none (got '" + refine + "')");
  if (args->has("order")) {
    const std::string order = args->get("order");
    if (order != "2" && order != "3" && order != "4")
      return fail("curvature: --order must be 2, 3 or 4 (got '" + order + "')");
    options.curvature.fitOrder = order[0] - '0';
  }
  // Default: auto (millimetreScaleFeatureOptions), or interpolate with an explicit --order.
  const std::string fit = args->get("fit", args->has("order") ? "interpolate" : "auto");
  if (fit == "interpolate") options.curvature.fit = CurvatureFit::kInterpolate;
  else if (fit == "approximate") options.curvature.fit = CurvatureFit::kApproximate;
  else if (fit == "auto") options.curvature.fit = CurvatureFit::kAuto;
  else return fail("curvature: --fit must be interpolate, approximate or auto (got '" + fit + "')");
  if (options.curvature.fit != CurvatureFit::kInterpolate && options.curvature.fitOrder != 2)
    return fail("curvature: --fit " + fit + " fits order 2 (auto: 2 or 4 itself); leave --order out (got --order " +
                args->get("order") + ")");

  if (args->has("smooth")) {
    auto smooth = args->number("smooth", kFeatureSmoothingIterations);
    if (!smooth) return fail("curvature: " + smooth.message());
    if (*smooth != std::floor(*smooth) || *smooth < 0 || *smooth > kMaxFeatureSmoothingIterations)
      return fail("curvature: --smooth must be a whole number of iterations 0.." +
                  std::to_string(kMaxFeatureSmoothingIterations) + " (got " + args->get("smooth") + ")");
    options.smoothing.iterations = static_cast<int>(*smooth);
  }
  if (args->has("gyri") && format != OutFormat::kGlb) return fail("curvature: --gyri needs a .glb output");

  const auto start = std::chrono::steady_clock::now();
  auto mesh = io::readMesh(meshPath);
  if (!mesh) return fail("curvature: " + mesh.message());
  io::GiftiLabelFile gyri;
  if (args->has("gyri")) {
    auto labels = io::readGiftiLabels(args->get("gyri"));
    if (!labels) return fail("curvature: " + labels.message());
    if (labels->keys.size() != mesh->vertices.size())
      return fail("curvature: " + args->get("gyri") + ": " + std::to_string(labels->keys.size()) +
                  " labels, but " + meshPath + " has " + std::to_string(mesh->vertices.size()) + " vertices");
    gyri = std::move(*labels);
  }
  ProgressPrinter printer("curvature", args->has("quiet"));
  auto features = surfaceFeatures(*mesh, options, printer.progress());
  if (!features) return fail("curvature: " + meshPath + ": " + features.message());

  Status written;
  if (format == OutFormat::kCsv) written = io::writeFileAtomic(outPath, csvTable(*mesh, *features, options.curvature.neighbourhood));
  else if (format == OutFormat::kPly) written = io::writePlyWithVertexData(outPath, *mesh, vertexArrays(*features));
  else if (format == OutFormat::kGifti) written = io::writeGiftiMetrics(outPath, vertexArrays(*features));
  else {
    io::GlbSurface glb = io::glbSurfaceOf(surfaceName, *mesh, *features, options.curvature.neighbourhood);
    if (args->has("gyri")) glb.gyrusIds = &gyri.keys;
    written = io::writeSurfaceGlb(outPath, {glb});
  }
  if (!written) return fail("curvature: " + written.message());
  if (args->has("extremal-points"))
    if (Status s = io::writeFileAtomic(args->get("extremal-points"), extremalCsv(*features)); !s)
      return fail("curvature: " + s.message());
  if (args->has("smoothed-mesh")) {
    const MeshAdjacency adjacency = buildMeshAdjacency(*mesh);
    TriangleMesh smoothed{options.smoothing.iterations > 0 ? taubinSmoothing(*mesh, adjacency, options.smoothing)
                                                           : mesh->vertices,
                          mesh->triangles};
    if (Status s = io::writeSurfaceByExtension(args->get("smoothed-mesh"), smoothed); !s)
      return fail("curvature: " + s.message());
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const auto& r = features->regions;
  int counts[4] = {0, 0, 0, 0};
  for (std::uint8_t t : r.regionType) ++counts[t & 3];
  int crests = 0;
  for (std::uint8_t k : features->extremalPoints.kind) crests += k == static_cast<std::uint8_t>(ExtremalKind::kCrest);
  int grown = 0, lowerOrder = 0;
  for (std::uint8_t fl : features->curvatures.flags) {
    grown += (fl & kCurvatureGrownNeighbourhood) != 0;
    lowerOrder += (fl & kCurvatureLowerOrder) != 0;
  }
  Json regions = Json::object();
  regions.set("protrusion", counts[1]).set("depression", counts[2]).set("saddle", counts[3]).set("plain", counts[0]);
  Json summary = Json::object();
  summary.set("command", "curvature")
      .set("mesh", meshPath)
      .set("out", outPath)
      .set("vertices", mesh->vertices.size())
      .set("triangles", mesh->triangles.size())
      .set("flatness", r.flatness)
      .set("regions", regions)
      .set("crest_points", crests)
      .set("valley_points", static_cast<int>(features->extremalPoints.kind.size()) - crests)
      .set("grown_neighbourhoods", grown)
      .set("fit_order", features->curvatures.chosenFit == CurvatureFit::kApproximate ? 2
                        : options.curvature.fit == CurvatureFit::kAuto         ? 4
                                                                               : options.curvature.fitOrder)
      .set("fit", features->curvatures.chosenFit == CurvatureFit::kApproximate ? "approximate" : "interpolate")
      .set("noise_sigma_mm", features->curvatures.noiseSigma)
      .set("lower_order_fits", lowerOrder)
      .set("smoothing_iterations", features->smoothing.iterations)
      .set("smoothing_rms_shift_mm", features->smoothingShiftMm)
      .set("time_s", std::round(seconds * 1000) / 1000);
  std::printf("%s\n", summary.dump().c_str());
  return 0;
}

}  // namespace bf::cli
