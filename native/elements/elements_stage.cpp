// The element stage: read, subdivide, measure, write (header:
// elements/elements_stage.h).
#include "elements/elements_stage.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/report_timings.h"
#include "elements/macro_element_set.h"
#include "elements/model_files.h"
#include "elements/model_properties.h"
#include "elements/point_location.h"
#include "io/file_io.h"
#include "io/gifti_io.h"
#include "io/model_glb_writer.h"
#include "io/model_msh_writer.h"
#include "io/model_vtu_writer.h"

namespace bf {

namespace {

// Where the folds are, for the refusal: the macro elements holding the most folded elements, at most five.
std::string foldsByMacroElement(const HexModel& model) {
  std::map<int, int> count;
  for (const auto& e : model.elements)
    if (!(e.minJacobian > 0)) ++count[e.macroElement];
  std::vector<std::pair<int, int>> ranked;
  for (const auto& [me, n] : count) ranked.emplace_back(-n, me);
  std::sort(ranked.begin(), ranked.end());
  if (count.size() == 1) return "; all in " + model.macroElements[ranked[0].second - 1].name;
  std::string text = "; folds in " + std::to_string(count.size()) + " macro elements, most in";
  for (size_t k = 0; k < ranked.size() && k < 5; ++k)
    text += (k ? ", " : " ") + model.macroElements[ranked[k].second - 1].name + " (" + std::to_string(-ranked[k].first) + ")";
  return text;
}

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The element of each vertex: its ME's element in the first (white) or last (pial) layer whose (u, v) range
// holds the vertex's (u, v).
Result<std::vector<int>> vertexElements(const HexModel& m, const std::string& dir, const std::string& surface,
                                        size_t vertices, bool pial, std::vector<int>* macroElements) {
  using R = Result<std::vector<int>>;
  const std::string labelPath = dir + "/" + surface + ".macro_elements.label.gii";
  const std::string uvPath = dir + "/" + surface + ".uv.func.gii";
  auto labels = io::readGiftiLabels(labelPath);
  if (!labels) return R::failFrom(labels);
  if (labels->keys.size() != vertices)
    return R::fail(labelPath + ": " + std::to_string(labels->keys.size()) + " labels, but " + dir + "/" + surface +
                   ".surf.gii has " + std::to_string(vertices) + " vertices");
  auto uv = io::readGiftiMetrics(uvPath);
  if (!uv) return R::failFrom(uv);
  const std::vector<double>*u = nullptr, *v = nullptr;
  for (const auto& a : *uv) {
    if (a.name == "u") u = &a.values;
    if (a.name == "v") v = &a.values;
  }
  if (!u || !v || u->size() != vertices || v->size() != vertices)
    return R::fail(uvPath + ": expected arrays u and v of " + std::to_string(vertices) + " values");
  std::vector<int> out(vertices, 0);
  if (macroElements) *macroElements = labels->keys;
  for (size_t i = 0; i < vertices; ++i) {
    const int k = labels->keys[i];
    if (k == 0) continue;
    if (k < 0 || k > static_cast<int>(m.macroElements.size()))
      return R::fail(labelPath + ": vertex " + std::to_string(i) + ": key " + std::to_string(k) +
                     " is not a macro element of macro_elements.json");
    const auto& me = m.macroElements[k - 1];
    const double U = (*u)[i], V = (*v)[i];
    if (!std::isfinite(U) || !std::isfinite(V))
      return R::fail(uvPath + ": vertex " + std::to_string(i) + ": (u, v) not finite in macro element " + std::to_string(k));
    const int layer = pial ? me.elements[2] - 1 : 0;
    int ei = 0, ej = 0;
    const HexElement* row = &m.elements[me.firstElement - 1 + static_cast<size_t>(layer) * me.elements[0] * me.elements[1]];
    while (ei + 1 < me.elements[0] && U > row[ei].u[1]) ++ei;
    while (ej + 1 < me.elements[1] && V > row[static_cast<size_t>(ej) * me.elements[0]].v[1]) ++ej;
    out[i] = row[static_cast<size_t>(ej) * me.elements[0] + ei].id;
  }
  return out;
}

}  // namespace

Result<ElementsResult> runElements(const std::string& dir, const SubdivisionOptions& options, const Progress& progress) {
  using R = Result<ElementsResult>;
  const auto start = std::chrono::steady_clock::now();
  Json steps = Json::object();
  auto t0 = start;
  auto step = [&](const char* name) {
    steps.set(name, secondsSince(t0));
    t0 = std::chrono::steady_clock::now();
  };
  const std::string jsonPath = dir + "/macro_elements.json";
  for (const char* f : {"macro_elements.json", "white.surf.gii", "pial.surf.gii", "white.macro_elements.label.gii",
                        "pial.macro_elements.label.gii", "white.uv.func.gii", "pial.uv.func.gii"})
    if (!std::filesystem::exists(dir + "/" + f))
      return R::fail(dir + ": missing " + f + " (not a macro-elements folder)");
  progress.report("elements: reading macro elements", 0.0);
  auto text = io::readJsonFile(jsonPath);
  if (!text) return R::failFrom(text);
  auto set = parseMacroElementSet(*text, jsonPath);
  if (!set) return R::failFrom(set);
  step("read");
  auto model = subdivideMacroElements(*set, options, progress);
  if (!model) return R::failFrom(model);
  step("subdivide");
  ElementsResult out;
  out.model = std::move(*model);
  out.quality = measureElementQuality(out.model, progress);
  step("quality");
  if (out.quality.inverted > 0) {
    const HexElement& e = out.model.elements[out.quality.firstInverted - 1];
    const auto& me = out.model.macroElements[e.macroElement - 1];
    return R::fail("no inverted elements: " + std::to_string(out.quality.inverted) + " of " +
                   std::to_string(out.model.elements.size()) + " elements fold (the first: element " +
                   std::to_string(e.id) + " of macro element " + std::to_string(me.id) + " (" + me.name + ") at [" +
                   std::to_string(e.index[0]) + "," + std::to_string(e.index[1]) + "," + std::to_string(e.index[2]) +
                   "], smallest Jacobian " + formatNumber(e.minJacobian) + " mm^3): its white and pial patches cross" +
                   foldsByMacroElement(out.model));
  }
  progress.report("elements: surface labels", 0.9);
  std::vector<int> whiteMe;
  for (int s = 0; s < 2; ++s) {
    const std::string name = s == 0 ? "white" : "pial";
    auto mesh = io::readGiftiSurface(dir + "/" + name + ".surf.gii");
    if (!mesh) return R::failFrom(mesh);
    auto labels = vertexElements(out.model, dir, name, mesh->vertices.size(), s == 1, s == 0 ? &whiteMe : nullptr);
    if (!labels) return R::failFrom(labels);
    (s == 0 ? out.white : out.pial) = std::move(*mesh);
    (s == 0 ? out.whiteLabels : out.pialLabels) = std::move(*labels);
  }
  step("labels");
  progress.report("elements: the five properties", 0.93);
  const PointLocator locator(out.model);
  const ModelProperties properties = measureModelProperties(out.model, locator, out.white, whiteMe, out.pial);
  step("properties");
  long long interior = 0, white = 0, pial = 0, border = 0;
  for (const auto& e : out.model.elements)
    for (auto f : e.faces) {
      interior += f == FaceKind::Interior;
      white += f == FaceKind::White;
      pial += f == FaceKind::Pial;
      border += f == FaceKind::Border;
    }
  steps.set("total_s", secondsSince(start));
  const auto& q = out.quality;
  out.report = Json::object()
                   .set("options", Json::object()
                                       .set("split", options.split)
                                       .set("layers", options.layers)
                                       .set("w", "linear")
                                       .set("layering", options.layering == Layering::Equivolume ? "equivolume"
                                                                                                  : "equidistant"))
                   .set("counts", Json::object()
                                      .set("lobes", static_cast<double>(out.model.lobes.size()))
                                      .set("gyri", static_cast<double>(out.model.gyri.size()))
                                      .set("macro_elements", static_cast<double>(out.model.macroElements.size()))
                                      .set("elements", static_cast<double>(out.model.elements.size()))
                                      .set("nodes", static_cast<double>(out.model.nodes.size())))
                   .set("faces", Json::object()
                                     .set("interior", interior / 2)
                                     .set("white", white)
                                     .set("pial", pial)
                                     .set("border", border))
                   .set("quality", Json::object()
                                       .set("inverted", q.inverted)
                                       .set("scaled_jacobian", Json::object()
                                                                   .set("min", q.minScaledJacobian)
                                                                   .set("p5", q.p5ScaledJacobian)
                                                                   .set("median", q.medianScaledJacobian))
                                       .set("min_jacobian_mm3", q.minJacobian))
                   .set("volume_mm3", q.volume)
                   .set("properties", properties.json())
                   .set("steps_s", steps);
  progress.report("elements: done", 1.0);
  return out;
}

Status writeElements(const std::string& dir, const ElementsResult& r) {
  auto staged = io::StagedFiles::open(dir, "elements");
  if (!staged) return staged.status();
  Json json = modelJson(r.model, "model.geometry.bin");
  json.set("report", r.report);
  if (auto s = io::writeFileAtomic(staged->path("model.json"), withoutTimings(json).dump(1)); !s) return s;
  if (auto s = io::writeFileAtomic(staged->path("model.geometry.bin"), modelGeometryBytes(r.model)); !s) return s;
  if (auto s = io::writeModelVtu(staged->path("model.vtu"), r.model); !s) return s;
  if (auto s = io::writeModelMsh(staged->path("model.msh"), r.model); !s) return s;
  if (auto s = io::writeModelGlb(staged->path("model.glb"), r.model); !s) return s;
  std::vector<io::GiftiLabel> table;
  table.push_back(io::labelWithColour(0, "non-neocortex"));
  for (const auto& e : r.model.elements) {
    const auto& me = r.model.macroElements[e.macroElement - 1];
    table.push_back(io::labelWithColour(e.id, me.name + "." + std::to_string(e.index[0] + 1) + "." +
                                                  std::to_string(e.index[1] + 1) + "." + std::to_string(e.index[2] + 1)));
  }
  const char* structure = r.model.hemisphere == "left" ? "CortexLeft" : "CortexRight";
  if (auto s = io::writeGiftiLabels(staged->path("white.elements.label.gii"), r.whiteLabels, table, structure); !s) return s;
  if (auto s = io::writeGiftiLabels(staged->path("pial.elements.label.gii"), r.pialLabels, table, structure); !s) return s;
  return staged->commit();
}

}  // namespace bf
