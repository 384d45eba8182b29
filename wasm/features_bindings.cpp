// embind bindings of the feature stage (shared/features/surface_features.h):
// principal curvatures, shape metrics, extremality and topological regions of
// a triangle mesh (thesis Chapter III), and the mesh-plane sections of
// shared/surfaces/mesh_plane_section.h the viewer draws.
//
// Same conventions as wasm/bindings.cpp (wasm/binding_helpers.h): flat typed
// arrays in and out (copied, so they stay valid when the heap grows), and every
// function returns {ok: false, error} instead of throwing.  The JS layer
// (wasm/features_api.mjs) checks argument types, lengths and index ranges
// first; the mesh is validated again here by triangleMeshFromArrays, which
// also guards direct raw calls.
//
// A mesh crosses the boundary as positions (Float32Array, 3 #V, x0 y0 z0 x1 ...)
// and indices (Uint32Array, 3 #T); positions are widened to double exactly, so
// the core sees the same numbers as the native CLI reading the same float32
// coordinates.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "binding_helpers.h"
#include "core/result.h"
#include "features/surface_features.h"
#include "surfaces/mesh_plane_section.h"
#include "surfaces/triangle_mesh.h"

namespace {

using emscripten::val;
using namespace bf::wasm;

// The mesh of positions (3 #V numbers) and indices (3 #T vertex indices), validated.
bf::Result<bf::TriangleMesh> meshFromVal(const val& jpositions, const val& jindices, const char* what) {
  using R = bf::Result<bf::TriangleMesh>;
  const std::vector<double> positions = numbers(jpositions);
  const std::vector<double> indices = numbers(jindices);
  const std::string w(what);
  if (std::string e = notTriples(w, "positions", positions.size()); !e.empty()) return R::fail(e);
  if (std::string e = notTriples(w, "indices", indices.size()); !e.empty()) return R::fail(e);
  std::vector<int> triangles(indices.size());
  const double nv = static_cast<double>(positions.size() / 3);
  for (size_t i = 0; i < indices.size(); ++i) {
    if (!(indices[i] >= 0 && indices[i] < nv && indices[i] == std::floor(indices[i])))
      return R::fail(w + ": index " + std::to_string(i) + " is not a vertex index in 0.." +
                     std::to_string(positions.size() / 3 - 1));
    triangles[i] = static_cast<int>(indices[i]);
  }
  auto mesh = bf::triangleMeshFromArrays(positions, triangles);
  if (!mesh) return R::fail(w + ": " + mesh.message());
  return mesh;
}

// The options of computeCurvature: a number (rings, the original 3-argument call) or an object
// {rings: 1..4 | radius: mm > 0, order: 2 | 3 | 4, fit: 'interpolate' | 'approximate' | 'auto'},
// every key optional (default 2 rings, order 2, interpolate), the same choices and the same rules
// as `brainforest curvature --rings K | --radius R --order N --fit F`.  Fails naming the parameter.
bf::Result<bf::CurvatureOptions> curvatureOptionsFromVal(const val& jopts) {
  using R = bf::Result<bf::CurvatureOptions>;
  const std::string w = "computeCurvature: ";
  bf::CurvatureOptions o;
  // A whole number in [lo, hi] from a JS number.
  auto wholeIn = [](const val& x, int lo, int hi, int& out) {
    if (!x.isNumber()) return false;
    const double d = x.as<double>();
    if (!(d >= lo && d <= hi && d == std::floor(d))) return false;
    out = static_cast<int>(d);
    return true;
  };
  // A value as the message shows it: strings quoted, everything else as String(x) says.
  auto shown = [](const val& x) {
    const std::string text = val::global("String")(x).as<std::string>();
    return x.isString() ? "'" + text + "'" : text;
  };
  const std::string type = jopts.typeOf().as<std::string>();
  if (type == "number") {
    if (!wholeIn(jopts, 1, 4, o.neighbourhood.rings))
      return R::fail(w + "rings must be 1, 2, 3 or 4 (got " + shown(jopts) + ")");
    return o;
  }
  if (type != "object" || jopts.isNull() || jopts.isArray())
    return R::fail(w + "options must be a number (rings) or an object {rings | radius, order, fit}, got " +
                   (jopts.isNull() ? std::string("null") : jopts.isArray() ? std::string("an array") : type));
  const std::vector<std::string> keys =
      emscripten::vecFromJSArray<std::string>(val::global("Object").call<val>("keys", jopts));
  for (const std::string& k : keys)
    if (k != "rings" && k != "radius" && k != "order" && k != "fit")
      return R::fail(w + "unknown option \"" + k + "\" (known: rings, radius, order, fit)");
  const val rings = jopts["rings"], radius = jopts["radius"], order = jopts["order"], fit = jopts["fit"];
  if (!rings.isUndefined() && !radius.isUndefined()) return R::fail(w + "give rings or radius, not both");
  if (!rings.isUndefined() && !wholeIn(rings, 1, 4, o.neighbourhood.rings))
    return R::fail(w + "rings must be 1, 2, 3 or 4 (got " + shown(rings) + ")");
  if (!radius.isUndefined()) {
    const double r = radius.isNumber() ? radius.as<double>() : NAN;
    if (!(r > 0 && std::isfinite(r))) return R::fail(w + "radius must be a finite number > 0 (mm) (got " + shown(radius) + ")");
    o.neighbourhood.radius = r;
  }
  if (!order.isUndefined() && !wholeIn(order, 2, 4, o.fitOrder))
    return R::fail(w + "order must be 2, 3 or 4 (got " + shown(order) + ")");
  std::string fitName = "interpolate";
  if (!fit.isUndefined()) {
    fitName = fit.isString() ? fit.as<std::string>() : std::string();
    if (fitName == "interpolate") o.fit = bf::CurvatureFit::kInterpolate;
    else if (fitName == "approximate") o.fit = bf::CurvatureFit::kApproximate;
    else if (fitName == "auto") o.fit = bf::CurvatureFit::kAuto;
    else return R::fail(w + "fit must be 'interpolate', 'approximate' or 'auto' (got " + shown(fit) + ")");
  }
  if (o.fit != bf::CurvatureFit::kInterpolate && o.fitOrder != 2)
    return R::fail(w + "fit '" + fitName + "' fits order 2 (auto: 2 or 4 itself); leave order out (got order " +
                   std::to_string(o.fitOrder) + ")");
  return o;
}

// computeCurvature(positions, indices, options) with options a number (rings) or an object
//   {rings | radius, order, fit} (curvatureOptionsFromVal) -> {ok, error, k1, k2, mean, gauss,
//   curvedness, shapeIndex, eMax, eMin: Float64Array (#V); region: Int32Array (#V, RegionType of
//   the vertex, as the CLI's `region` column); regionId: Int32Array (#V, index of its topological
//   region); d1, d2: Float32Array (3 #V, unit principal directions); normal: Float32Array (3 #V);
//   crest, valley: Uint32Array (#crest, #valley points: the vertex that found each extremal point
//   of that kind, in the order of SurfaceFeatures::extremalPoints, which is the order of the CLI's
//   --extremal-points rows and of a glb's crest_points / valley_points);
//   fit: 'interpolate' | 'approximate' and fitOrder: 2 | 3 | 4 (what was fitted: auto's choice),
//   noiseSigma (mm, auto only, else 0), lowerOrderFits, grownNeighbourhoods (vertex counts): the
//   CLI summary's fit, fit_order, noise_sigma_mm, lower_order_fits, grown_neighbourhoods}
val computeCurvature(const val& jpositions, const val& jindices, const val& jopts) {
  auto mesh = meshFromVal(jpositions, jindices, "computeCurvature");
  if (!mesh) return failure(mesh.message());
  auto curvature = curvatureOptionsFromVal(jopts);
  if (!curvature) return failure(curvature.message());
  bf::SurfaceFeatureOptions options;
  options.curvature = *curvature;
  auto f = bf::surfaceFeatures(*mesh, options);
  if (!f) return failure("computeCurvature: " + f.message());
  val r = success();
  r.set("k1", typedArrayCopy("Float64Array", f->curvatures.k1));
  r.set("k2", typedArrayCopy("Float64Array", f->curvatures.k2));
  r.set("mean", typedArrayCopy("Float64Array", f->metrics.mean));
  r.set("gauss", typedArrayCopy("Float64Array", f->metrics.gauss));
  r.set("curvedness", typedArrayCopy("Float64Array", f->metrics.curvedness));
  r.set("shapeIndex", typedArrayCopy("Float64Array", f->metrics.shapeIndex));
  r.set("eMax", typedArrayCopy("Float64Array", f->extremality.eMax));
  r.set("eMin", typedArrayCopy("Float64Array", f->extremality.eMin));
  const std::vector<int> region(f->regions.vertexType.begin(), f->regions.vertexType.end());
  r.set("region", typedArrayCopy("Int32Array", region));
  r.set("regionId", typedArrayCopy("Int32Array", f->regions.vertexRegion));
  const std::vector<float> d1(f->curvatures.direction1.begin(), f->curvatures.direction1.end());
  const std::vector<float> d2(f->curvatures.direction2.begin(), f->curvatures.direction2.end());
  const std::vector<float> normal(f->curvatures.normal.begin(), f->curvatures.normal.end());
  r.set("d1", typedArrayCopy("Float32Array", d1));
  r.set("d2", typedArrayCopy("Float32Array", d2));
  r.set("normal", typedArrayCopy("Float32Array", normal));
  std::vector<std::uint32_t> crest, valley;
  const bf::ExtremalPoints& e = f->extremalPoints;
  for (size_t i = 0; i < e.vertex.size(); ++i)
    (e.kind[i] == static_cast<std::uint8_t>(bf::ExtremalKind::kCrest) ? crest : valley)
        .push_back(static_cast<std::uint32_t>(e.vertex[i]));
  r.set("crest", typedArrayCopy("Uint32Array", crest));
  r.set("valley", typedArrayCopy("Uint32Array", valley));
  const bf::PrincipalCurvatures& pc = f->curvatures;
  const bool approximated = pc.chosenFit == bf::CurvatureFit::kApproximate;
  r.set("fit", std::string(approximated ? "approximate" : "interpolate"));
  r.set("fitOrder", approximated ? 2 : options.curvature.fit == bf::CurvatureFit::kAuto ? 4 : options.curvature.fitOrder);
  r.set("noiseSigma", pc.noiseSigma);
  int grown = 0, lowerOrder = 0;
  for (std::uint8_t fl : pc.flags) {
    grown += (fl & bf::kCurvatureGrownNeighbourhood) != 0;
    lowerOrder += (fl & bf::kCurvatureLowerOrder) != 0;
  }
  r.set("lowerOrderFits", lowerOrder);
  r.set("grownNeighbourhoods", grown);
  return r;
}

// sliceMesh(positions, indices, point (3 numbers), normal (3 numbers)) -> {ok, error,
//   points: Float32Array (3 #points), offsets: Uint32Array (#polylines + 1; polyline i is
//   points offsets[i] .. offsets[i+1]-1), closed: Uint8Array (#polylines, 1 = closed loop whose
//   first point is not repeated)}
val sliceMesh(const val& jpositions, const val& jindices, const val& jpoint, const val& jnormal) {
  auto mesh = meshFromVal(jpositions, jindices, "sliceMesh");
  if (!mesh) return failure(mesh.message());
  const std::vector<double> p = numbers(jpoint);
  const std::vector<double> n = numbers(jnormal);
  if (p.size() != 3 || n.size() != 3) return failure("sliceMesh: point and normal must have 3 numbers each");
  auto s = bf::slice(*mesh, Eigen::Vector3d(p[0], p[1], p[2]), Eigen::Vector3d(n[0], n[1], n[2]));
  if (!s) return failure("sliceMesh: " + s.message());
  std::vector<float> points;
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::uint8_t> closed;
  for (const auto& pl : s->polylines) {
    for (const auto& q : pl.points)
      for (int c = 0; c < 3; ++c) points.push_back(static_cast<float>(q[c]));
    offsets.push_back(static_cast<std::uint32_t>(points.size() / 3));
    closed.push_back(pl.closed ? 1 : 0);
  }
  val r = success();
  r.set("points", typedArrayCopy("Float32Array", points));
  r.set("offsets", typedArrayCopy("Uint32Array", offsets));
  r.set("closed", typedArrayCopy("Uint8Array", closed));
  return r;
}

}  // namespace

EMSCRIPTEN_BINDINGS(brainforest_features) {
  emscripten::function("computeCurvature", &computeCurvature);
  emscripten::function("sliceMesh", &sliceMesh);
}
