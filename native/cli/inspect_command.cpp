// `brainforest inspect FILE`: a JSON summary of any BrainForest file.  The
// kind is detected from the content (the "format" key of JSON files); each
// kind has its own summarizer, so adding one is adding a row to kKinds.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "anatomy/anatomy_json.h"
#include "cli/args.h"
#include "cli/commands.h"
#include "contours/contour_stack_io.h"
#include "core/json.h"
#include "core/json_cursor.h"
#include "io/file_io.h"
#include "io/gifti_io.h"
#include "io/nifti_io.h"
#include "neurons/swc.h"

namespace bf::cli {
namespace {

const char* kInspectUsage =
    "usage: brainforest inspect FILE\n"
    "Validates FILE and prints a one-line JSON summary of it on stdout.\n"
    "Known kinds: contour stacks (brainforest-contours v1), build reports (brainforest-build-report v1),\n"
    "gyral anatomies (brainforest-anatomy v1), finite-element models (brainforest-model v1), NIfTI-1 volumes (.nii, .nii.gz), GIFTI labels (.label.gii)\n"
    "and metrics (.func.gii, .shape.gii), SWC neuron morphologies (.swc: template cells and drawer files, cell by cell).\n";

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

// anatomy.json, validated as the macro-element stage reads it: the hierarchy's
// counts and how much of the gyri's borders the sulcal-depth watershed put on
// a fundus (by length, on each surface).
Result<Json> inspectAnatomy(const std::string& text) {
  auto json = parseJson(text);
  if (!json) return Result<Json>::failFrom(json);
  auto anatomy = anatomyFromJson(*json);
  if (!anatomy) return Result<Json>::fail("invalid anatomy: " + anatomy.message());
  Json lobes = Json::array();
  for (const Lobe& l : anatomy->lobes) {
    Json j = Json::object();
    j.set("id", l.id).set("name", l.name).set("gyri", l.gyri.size());
    lobes.push(std::move(j));
  }
  double length[2] = {0, 0}, onFundus[2] = {0, 0}, neocortex[2] = {0, 0};
  size_t fundusCount = 0, ribs = 0;
  for (const SulcalBoundary& b : anatomy->boundaries) {
    length[0] += b.lengthPialMm;
    length[1] += b.lengthWhiteMm;
    if (!b.onFundus) continue;
    ++fundusCount;
    onFundus[0] += b.lengthPialMm;
    onFundus[1] += b.lengthWhiteMm;
  }
  for (const Gyrus& g : anatomy->gyri) {
    neocortex[0] += g.areaPialMm2;
    neocortex[1] += g.areaWhiteMm2;
    ribs += g.ribs.size();
  }
  auto pair = [](Json pial, Json white) {
    Json j = Json::object();
    j.set("pial", std::move(pial)).set("white", std::move(white));
    return j;
  };
  auto fraction = [](double part, double whole) { return whole > 0 ? Json(part / whole) : Json(); };
  Json summary = Json::object();
  summary.set("kind", "anatomy")
      .set("valid", true)
      .set("hemisphere", *json->find("hemisphere"))
      .set("lobes", std::move(lobes))
      .set("gyri", anatomy->gyri.size())
      .set("ribs", ribs)
      .set("boundaries", anatomy->boundaries.size())
      .set("boundaries_on_fundus", fundusCount)
      .set("border_length_mm", pair(length[0], length[1]))
      .set("fundus_length_fraction", pair(fraction(onFundus[0], length[0]), fraction(onFundus[1], length[1])))
      .set("neocortex_area_mm2", pair(neocortex[0], neocortex[1]))
      .set("non_neocortex_area_mm2", pair(anatomy->nonNeocortexPialMm2, anatomy->nonNeocortexWhiteMm2));
  return summary;
}

bool endsWith(const std::string& path, const std::string& e) {
  return path.size() > e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
}

bool isNiftiPath(const std::string& path) { return endsWith(path, ".nii") || endsWith(path, ".nii.gz"); }

// An SWC file (template cell or drawer file; docs/formats.md "SWC cells and drawer trees"), validated as
// neurons assign reads it, then cell by cell: points, cable length, the soma (root) position and whether the
// root is a soma (type 1), the point count per type.
Result<Json> inspectSwc(const std::string& path) {
  auto text = io::readTextFile(path);
  if (!text) return Result<Json>::failFrom(text);
  auto file = parseSwc(*text, path);
  if (!file) return Result<Json>::failFrom(file);
  std::map<int, size_t> types;
  size_t points = 0, notSoma = 0;
  double length = 0;
  Json cells = Json::array();
  for (const SwcCell& c : file->cells) {
    for (const SwcPoint& p : c.points) ++types[p.type];
    points += c.points.size();
    const double l = cableLength(c);
    length += l;
    const bool somaRoot = c.points[0].type == kSwcSoma;
    if (!somaRoot) ++notSoma;
    if (cells.size() < 1000) {
      const Eigen::Vector3d& x = c.points[0].position;
      cells.push(Json::object()
                     .set("points", c.points.size())
                     .set("cable_length", l)
                     .set("soma", Json::numbers(x.data(), x.data() + 3))
                     .set("soma_root", somaRoot));
    }
  }
  Json byType = Json::object();
  for (const auto& [t, n] : types) byType.set(std::to_string(t), n);
  std::string units = "um";
  for (const std::string& c : file->comments)
    if (c.rfind(" units: mm", 0) == 0) units = "mm";
  Json summary = Json::object();
  summary.set("kind", "swc")
      .set("cells", file->cells.size())
      .set("points", points)
      .set("cable_length", length)
      .set("units", units)
      .set("roots_not_soma", notSoma)
      .set("types", std::move(byType))
      .set("cell_list", std::move(cells));
  return summary;
}

// A GIFTI label file: each key of the table with its name and vertex count.
Result<Json> inspectLabels(const std::string& path) {
  auto file = io::readGiftiLabels(path);
  if (!file) return Result<Json>::failFrom(file);
  std::map<int, size_t> count;
  for (int k : file->keys) ++count[k];
  const size_t keysUsed = count.size();  // before the table's unused keys enter `count` below
  Json labels = Json::array();
  for (const io::GiftiLabel& l : file->table) {
    Json j = Json::object();
    j.set("key", l.key).set("name", l.name).set("vertices", count[l.key]);
    labels.push(std::move(j));
  }
  Json summary = Json::object();
  summary.set("kind", "labels")
      .set("vertices", file->keys.size())
      .set("keys_used", keysUsed)
      .set("labels", std::move(labels));
  return summary;
}

// A GIFTI metric file: each named array's range.
Result<Json> inspectMetrics(const std::string& path) {
  auto arrays = io::readGiftiMetrics(path);
  if (!arrays) return Result<Json>::failFrom(arrays);
  Json list = Json::array();
  for (const io::NamedVertexArray& a : *arrays) {
    double lo = INFINITY, hi = -INFINITY;
    size_t nonFinite = 0;
    for (double v : a.values) {
      if (!std::isfinite(v)) {
        ++nonFinite;
        continue;
      }
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    Json j = Json::object();
    j.set("name", a.name).set("min", lo).set("max", hi).set("non_finite", nonFinite);
    list.push(std::move(j));
  }
  Json summary = Json::object();
  summary.set("kind", "metrics").set("vertices", arrays->front().values.size()).set("arrays", std::move(list));
  return summary;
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

// A finite-element model (model.json of `brainforest elements`): counts per level, element quality and
// symmetry of the face neighbours recomputed from its arrays, and the thesis's five properties (V-B) as the
// stage measured them against its surfaces (docs/formats.md "Finite-element model").
Result<Json> inspectModel(const std::string& text) {
  auto json = parseJson(text);
  if (!json) return Result<Json>::failFrom(json);
  const Json* elements = json->find("elements");
  const Json* counts = json->find("counts");
  if (!elements || !elements->isObject() || !counts) return Result<Json>::fail("not a model: no elements or counts");
  const Json* sj = elements->find("scaled_jacobian");
  const Json* mj = elements->find("min_jacobian_mm3");
  const Json* vol = elements->find("volume_mm3");
  const Json* nb = elements->find("neighbours");
  const size_t n = static_cast<size_t>(elements->find("count") ? elements->find("count")->asNumber() : 0);
  if (!sj || !mj || !vol || !nb || sj->size() != n || mj->size() != n || vol->size() != n || nb->size() != 6 * n)
    return Result<Json>::fail("elements: arrays scaled_jacobian, min_jacobian_mm3, volume_mm3, neighbours missing or of the wrong size");
  std::vector<double> q(n);
  long long inverted = 0, asymmetric = 0;
  double volume = 0;
  for (size_t i = 0; i < n; ++i) {
    q[i] = (*sj)[i].asNumber();
    inverted += !((*mj)[i].asNumber() > 0);
    volume += (*vol)[i].asNumber();
    for (int f = 0; f < 6; ++f) {
      const double o = (*nb)[6 * i + f].asNumber();
      if (o == 0) continue;
      if (!(o >= 1 && o <= static_cast<double>(n))) {
        ++asymmetric;
        continue;
      }
      bool back = false;
      for (int g = 0; g < 6; ++g) back = back || (*nb)[6 * (static_cast<size_t>(o) - 1) + g].asNumber() == static_cast<double>(i + 1);
      asymmetric += !back;
    }
  }
  std::sort(q.begin(), q.end());
  auto at = [&](double f) { return q.empty() ? 0.0 : q[static_cast<size_t>(std::floor(f * (q.size() - 1) + 0.5))]; };
  Json summary = Json::object();
  summary.set("kind", "model").set("hemisphere", json->find("hemisphere") ? *json->find("hemisphere") : Json()).set("counts", *counts);
  summary.set("quality", Json::object()
                             .set("inverted", inverted)
                             .set("scaled_jacobian", Json::object().set("min", at(0)).set("p5", at(0.05)).set("median", at(0.5))))
      .set("volume_mm3", volume)
      .set("neighbours_not_symmetric", asymmetric);
  if (const Json* report = json->find("report"))
    if (const Json* properties = report->find("properties")) summary.set("properties", *properties);
  return summary;
}

struct Kind {
  const char* format;  // value of the "format" key
  Result<Json> (*summarize)(const std::string& text);
};

const Kind kKinds[] = {
    {"brainforest-contours", inspectContours},
    {"brainforest-build-report", inspectBuildReport},
    {"brainforest-anatomy", inspectAnatomy},
    {"brainforest-model", inspectModel},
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
  Result<Json> (*byName)(const std::string&) = nullptr;
  if (isNiftiPath(path)) byName = inspectVolume;
  if (endsWith(path, ".label.gii")) byName = inspectLabels;
  if (endsWith(path, ".func.gii") || endsWith(path, ".shape.gii")) byName = inspectMetrics;
  if (endsWith(path, ".swc") || endsWith(path, ".SWC")) byName = inspectSwc;
  if (byName) {
    auto summary = byName(path);
    if (!summary) return fail(summary.message());
    std::printf("%s\n", summary->dump().c_str());
    return 0;
  }
  auto text = io::readTextFile(path);
  if (!text) return fail(text.message());

  // The kind from the top level's "format" without a document tree of the file (a contour stack is read as
  // a stream, with no size limit); the other kinds parse into a tree and are refused above --max-json-mb.
  if (Status s = validateJson(*text); !s) return fail(path + ": not JSON: " + s.message());
  Json format;
  if (auto span = JsonCursor::member(*text, "format"); span && JsonCursor(*span).peekType() == Json::Type::String)
    if (auto parsed = parseJson(*span)) format = std::move(*parsed);
  if (!format.isString()) return fail(path + ": unknown kind of file (no \"format\" key)");
  for (const Kind& kind : kKinds) {
    if (format.asString() != kind.format) continue;
    if (kind.summarize != inspectContours)
      if (Status s = io::checkJsonSize(path, text->size()); !s) return fail(s.message());
    auto summary = kind.summarize(*text);
    if (!summary) return fail(path + ": " + summary.message());
    std::printf("%s\n", summary->dump().c_str());
    return 0;
  }
  return fail(path + ": unknown format \"" + format.asString() + "\"");
}

}  // namespace bf::cli
