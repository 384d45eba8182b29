// embind bindings of the finite-element model (shared/elements/): a model read
// from the bytes of model.json and model.geometry.bin (parseModel, the format
// of docs/formats.md "Finite-element model"), point location in it
// (PointLocator: the element of smallest id holding a point and the local
// (u, v, w) there, as `brainforest locate`), the tricubic forward map
// local -> world, and the hierarchy.  Thesis V-B, VI-D/E.
//
// Unlike the stateless functions of the other bindings, a model is a class,
// ElementModel, so that the locator's grid is built once and kept between
// calls: `new raw.ElementModel()`, `load(...)`, then any number of locate /
// mapPoints calls, and `delete()` to free its WASM memory (embind objects are
// not garbage collected).  The JS layer (wasm/elements_api.mjs) wraps it.
//
// Same conventions as wasm/bindings.cpp (wasm/binding_helpers.h) otherwise: flat
// typed arrays in and out (copied, so they stay valid when the heap grows), and
// every method returns {ok: false, error} instead of throwing.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "binding_helpers.h"
#include "core/json.h"
#include "core/result.h"
#include "elements/hex_model.h"
#include "elements/model_files.h"
#include "elements/point_location.h"
#include "elements/tricubic_map.h"

namespace {

using emscripten::val;
using namespace bf::wasm;

bf::Json ids(const std::vector<int>& v) { return bf::Json::numbers(v.begin(), v.end()); }

class ElementModel {
 public:
  // load(json, geometry, jsonName, geometryName) -> {ok, error}: json and geometry are the files'
  // bytes (embind copies a Uint8Array into std::string as is; a JS string of model.json is encoded
  // as UTF-8); the names are those the core's messages use ("model.json: elements.count: ...").
  // Replaces a model loaded before; on failure the object holds no model.
  val load(const std::string& json, const std::string& geometry, const std::string& jsonName,
           const std::string& geometryName) {
    loaded_.reset();
    bf::Result<bf::HexModel> model = bf::parseModel(json, jsonName, geometry, geometryName);
    if (!model) return failure(model.message());
    loaded_ = std::make_unique<Loaded>(std::move(*model));
    return success();
  }

  bool isLoaded() const { return static_cast<bool>(loaded_); }

  // summary() -> {ok, summary: JSON text}:
  //   {hemisphere, counts: {lobes, gyri, macroElements, elements, nodes},
  //    bbox: {min: [x, y, z], max: [x, y, z]} (of the nodes, world mm; null without nodes),
  //    lobes: [{id, name, gyri: [ids]}], gyri: [{id, name, lobe, macroElements: [ids]}],
  //    macroElements: [{id, name, gyrus, lobe, neighbours: [4 ids or null], elements: [nu, nv, nw],
  //                     firstElement}]}
  val summary() const {
    if (!loaded_) return failure("summary: no model loaded");
    const bf::HexModel& m = loaded_->model;
    std::vector<std::vector<int>> lobeGyri(m.lobes.size()), gyrusMes(m.gyri.size());
    auto indexOf = [](const auto& list, int id) -> int {
      for (size_t i = 0; i < list.size(); ++i)
        if (list[i].id == id) return static_cast<int>(i);
      return -1;
    };
    for (const auto& g : m.gyri)
      if (int l = indexOf(m.lobes, g.lobe); l >= 0) lobeGyri[l].push_back(g.id);
    for (const auto& me : m.macroElements)
      if (int g = indexOf(m.gyri, me.gyrus); g >= 0) gyrusMes[g].push_back(me.id);
    bf::Json lobes = bf::Json::array(), gyri = bf::Json::array(), mes = bf::Json::array();
    for (size_t i = 0; i < m.lobes.size(); ++i)
      lobes.push(bf::Json::object()
                     .set("id", m.lobes[i].id)
                     .set("name", m.lobes[i].name)
                     .set("gyri", ids(lobeGyri[i])));
    for (size_t i = 0; i < m.gyri.size(); ++i)
      gyri.push(bf::Json::object()
                    .set("id", m.gyri[i].id)
                    .set("name", m.gyri[i].name)
                    .set("lobe", m.gyri[i].lobe)
                    .set("macroElements", ids(gyrusMes[i])));
    for (const auto& me : m.macroElements) {
      bf::Json nb = bf::Json::array();
      for (int x : me.neighbours) nb.push(x ? bf::Json(x) : bf::Json());
      mes.push(bf::Json::object()
                   .set("id", me.id)
                   .set("name", me.name)
                   .set("gyrus", me.gyrus)
                   .set("lobe", me.lobe)
                   .set("neighbours", nb)
                   .set("elements", bf::Json::numbers(me.elements.begin(), me.elements.end()))
                   .set("firstElement", me.firstElement));
    }
    Eigen::AlignedBox3d box;
    for (const auto& p : m.nodes) box.extend(p);
    bf::Json bbox;
    if (!m.nodes.empty())
      bbox = bf::Json::object()
                 .set("min", bf::Json::numbers(box.min().data(), box.min().data() + 3))
                 .set("max", bf::Json::numbers(box.max().data(), box.max().data() + 3));
    bf::Json j = bf::Json::object();
    j.set("hemisphere", m.hemisphere)
        .set("counts", bf::Json::object()
                           .set("lobes", static_cast<double>(m.lobes.size()))
                           .set("gyri", static_cast<double>(m.gyri.size()))
                           .set("macroElements", static_cast<double>(m.macroElements.size()))
                           .set("elements", static_cast<double>(m.elements.size()))
                           .set("nodes", static_cast<double>(m.nodes.size())))
        .set("bbox", bbox)
        .set("lobes", lobes)
        .set("gyri", gyri)
        .set("macroElements", mes);
    val r = success();
    r.set("summary", j.dump());
    return r;
  }

  // elementParents() -> {ok, macroElement, gyrus, lobe: Int32Array (E)}: entry id - 1 of each is
  // element id's macro element, gyrus and lobe (the CLI's LOCATED.csv columns).
  val elementParents() const {
    if (!loaded_) return failure("elementParents: no model loaded");
    const auto& elements = loaded_->model.elements;
    std::vector<int32_t> me(elements.size()), gyrus(elements.size()), lobe(elements.size());
    for (size_t i = 0; i < elements.size(); ++i) {
      me[i] = elements[i].macroElement;
      gyrus[i] = elements[i].gyrus;
      lobe[i] = elements[i].lobe;
    }
    val r = success();
    r.set("macroElement", typedArrayCopy("Int32Array", me));
    r.set("gyrus", typedArrayCopy("Int32Array", gyrus));
    r.set("lobe", typedArrayCopy("Int32Array", lobe));
    return r;
  }

  // locate(points: Float64Array (3 n, world mm), tolerance) -> {ok, element: Int32Array (n, id or
  // 0 where no element holds the point), local: Float64Array (3 n, (u, v, w) in [0, 1], NaN where
  // element is 0)}.  PointLocator::locate, the element of smallest id within `tolerance` of whose
  // parameter cube the point is.  A non-finite coordinate is an error.
  val locate(const val& jpoints, double tolerance) const {
    if (!loaded_) return failure("locate: no model loaded");
    if (!(tolerance >= 0 && tolerance < 0.5)) return failure("locate: the tolerance must be in [0, 0.5)");
    const std::vector<double> points = copyTypedArray<double>(jpoints);
    if (std::string e = notTriples("locate", "points", points.size()); !e.empty()) return failure(e);
    for (size_t i = 0; i < points.size(); ++i)
      if (!std::isfinite(points[i]))
        return failure("locate: points[" + std::to_string(i) + "] (point " + std::to_string(i / 3) +
                       ") is not a finite number");
    const size_t n = points.size() / 3;
    std::vector<int32_t> element(n, 0);
    std::vector<double> local(3 * n, std::numeric_limits<double>::quiet_NaN());
    for (size_t i = 0; i < n; ++i) {
      const bf::Location found = loaded_->locator.locate(
          Eigen::Vector3d(points[3 * i], points[3 * i + 1], points[3 * i + 2]), tolerance);
      if (!found.element) continue;
      element[i] = found.element;
      for (int d = 0; d < 3; ++d) local[3 * i + d] = found.local[d];
    }
    val r = success();
    r.set("element", typedArrayCopy("Int32Array", element));
    r.set("local", typedArrayCopy("Float64Array", local));
    return r;
  }

  // mapPoints(element: Int32Array (n), local: Float64Array (3 n)) -> {ok, points: Float64Array
  // (3 n)}: the tricubic map of each element at its (u, v, w) (extrapolated outside [0, 1]^3);
  // NaN for element 0, the "none" of locate, so that mapPoints(locate(x)) is x or NaN.
  val mapPoints(const val& jelements, const val& jlocal) const {
    if (!loaded_) return failure("mapPoints: no model loaded");
    const std::vector<int32_t> element = copyTypedArray<int32_t>(jelements);
    const std::vector<double> local = copyTypedArray<double>(jlocal);
    if (local.size() != 3 * element.size())
      return failure("mapPoints: local has " + std::to_string(local.size()) +
                     " numbers, expected 3 per element id (" + std::to_string(3 * element.size()) + ")");
    const bf::HexModel& m = loaded_->model;
    const int count = static_cast<int>(m.elements.size());
    for (size_t i = 0; i < element.size(); ++i)
      if (element[i] < 0 || element[i] > count)
        return failure("mapPoints: element[" + std::to_string(i) + "] = " + std::to_string(element[i]) +
                       " is not an element id (1.." + std::to_string(count) + ", or 0 for none)");
    for (size_t i = 0; i < local.size(); ++i)
      if (!std::isfinite(local[i]) && element[i / 3] != 0)
        return failure("mapPoints: local[" + std::to_string(i) + "] is not a finite number");
    std::vector<double> out(local.size(), std::numeric_limits<double>::quiet_NaN());
    int cached = 0;
    bf::ElementNodes nodes;
    for (size_t i = 0; i < element.size(); ++i) {
      if (!element[i]) continue;
      if (element[i] != cached) {
        nodes = bf::elementNodes(m, m.elements[element[i] - 1]);
        cached = element[i];
      }
      const Eigen::Vector3d x =
          bf::mapTricubic(nodes, Eigen::Vector3d(local[3 * i], local[3 * i + 1], local[3 * i + 2]));
      for (int d = 0; d < 3; ++d) out[3 * i + d] = x[d];
    }
    val r = success();
    r.set("points", typedArrayCopy("Float64Array", out));
    return r;
  }

 private:
  // The locator keeps a reference to the model: both live in one heap block that never moves.
  struct Loaded {
    explicit Loaded(bf::HexModel m) : model(std::move(m)), locator(model) {}
    bf::HexModel model;
    bf::PointLocator locator;
  };
  std::unique_ptr<Loaded> loaded_;
};

}  // namespace

EMSCRIPTEN_BINDINGS(brainforest_elements) {
  emscripten::class_<ElementModel>("ElementModel")
      .constructor<>()
      .function("load", &ElementModel::load)
      .function("isLoaded", &ElementModel::isLoaded)
      .function("summary", &ElementModel::summary)
      .function("elementParents", &ElementModel::elementParents)
      .function("locate", &ElementModel::locate)
      .function("mapPoints", &ElementModel::mapPoints);
}
