// embind bindings of the spline stage (shared/splines/): FITPACK-equivalent
// grid-surface and curve fits, and the sampling the viewer draws (a surface
// mesh with normals, iso-parametric polylines).  Thesis Chapter IV.
//
// Same conventions as wasm/bindings.cpp (wasm/binding_helpers.h): flat typed
// arrays in and out (copied, so they stay valid when the heap grows), and every
// function returns {ok: false, error} instead of throwing.  The JS layer
// (wasm/splines_api.mjs) checks argument types first; the checks here
// are the contract the core relies on and also guard direct raw calls.
//
// A surface spline crosses the boundary as the object fitGridSurface returns:
//   {degreeU, degreeV, dim, knotsU: Float64Array (nu), knotsV: Float64Array (nv),
//    coefficients: Float64Array ((nu-ku-1)(nv-kv-1) dim, u-major), periodicU, periodicV,
//    residual, smoothingP}
// in the FITPACK layout of shared/splines/bspline_surface.h and SPLINE.json.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "binding_helpers.h"
#include "core/result.h"
#include "splines/bspline_curve.h"
#include "splines/bspline_surface.h"
#include "splines/curve_fit.h"
#include "splines/grid_surface_fit.h"
#include "splines/spline_surface_geometry.h"

namespace {

using emscripten::val;
using namespace bf::wasm;

// Largest sample grid of one evaluateSurfaceGrid / isoLines call (16 M points, 200 MB of
// Float32 positions): beyond that the caller has made a mistake, not a finer picture.
constexpr double kMaxSamples = 16.0 * 1024 * 1024;

// The property `key` of `object` as a number, or NaN when absent or not a number.
double numberProperty(const val& object, const char* key) {
  const val p = object[key];
  return p.isNumber() ? p.as<double>() : std::numeric_limits<double>::quiet_NaN();
}

bool boolProperty(const val& object, const char* key) {
  const val p = object[key];
  return p.isTrue();
}

std::string checkKnots(const std::vector<double>& knots, int degree, const char* name) {
  const std::string n(name);
  if (knots.size() < static_cast<size_t>(2 * (degree + 1)))
    return n + ": " + std::to_string(knots.size()) + " knots, a degree " + std::to_string(degree) +
           " spline needs at least " + std::to_string(2 * (degree + 1));
  if (!isFiniteVector(knots)) return n + ": knots must be finite numbers";
  for (size_t i = 1; i < knots.size(); ++i)
    if (knots[i] < knots[i - 1]) return n + ": knots must be non-decreasing (knot " + std::to_string(i) + ")";
  if (!(knots[degree] < knots[knots.size() - degree - 1])) return n + ": the parameter domain is empty";
  return {};
}

// A BSplineSurface from the object above, validated (the evaluator assumes a consistent layout).
bf::Result<bf::BSplineSurface> surfaceFromVal(const val& spline) {
  using R = bf::Result<bf::BSplineSurface>;
  if (spline.typeOf().as<std::string>() != "object" || spline.isNull())
    return R::fail("spline: expected an object");
  bf::BSplineSurface s;
  const double ku = numberProperty(spline, "degreeU"), kv = numberProperty(spline, "degreeV");
  const double dim = numberProperty(spline, "dim");
  for (double k : {ku, kv})
    if (!(k >= 1 && k <= 5 && k == std::floor(k))) return R::fail("spline: degrees must be integers in 1..5");
  if (!(dim == 1 || dim == 3))
    return R::fail("spline: dim must be 1 (height field) or 3 (parametric surface)");
  s.degreeU = static_cast<int>(ku);
  s.degreeV = static_cast<int>(kv);
  s.dim = static_cast<int>(dim);
  s.knotsU = numbers(spline["knotsU"]);
  s.knotsV = numbers(spline["knotsV"]);
  s.coefficients = numbers(spline["coefficients"]);
  s.periodicU = boolProperty(spline, "periodicU");
  s.periodicV = boolProperty(spline, "periodicV");
  if (std::string e = checkKnots(s.knotsU, s.degreeU, "spline.knotsU"); !e.empty()) return R::fail(e);
  if (std::string e = checkKnots(s.knotsV, s.degreeV, "spline.knotsV"); !e.empty()) return R::fail(e);
  const size_t expected = size_t(s.coefficientsU()) * size_t(s.coefficientsV()) * size_t(s.dim);
  if (s.coefficients.size() != expected)
    return R::fail("spline.coefficients: " + std::to_string(s.coefficients.size()) +
                   " numbers, the knots and dim call for " + std::to_string(expected) +
                   " ((nu-ku-1) (nv-kv-1) dim)");
  if (!isFiniteVector(s.coefficients)) return R::fail("spline.coefficients: must be finite numbers");
  s.residual = numberProperty(spline, "residual");
  s.smoothingP = numberProperty(spline, "smoothingP");
  return s;
}

val surfaceToVal(const bf::BSplineSurface& s) {
  val r = success();
  r.set("degreeU", s.degreeU);
  r.set("degreeV", s.degreeV);
  r.set("dim", s.dim);
  r.set("knotsU", typedArrayCopy("Float64Array", s.knotsU));
  r.set("knotsV", typedArrayCopy("Float64Array", s.knotsV));
  r.set("coefficients", typedArrayCopy("Float64Array", s.coefficients));
  r.set("periodicU", s.periodicU);
  r.set("periodicV", s.periodicV);
  r.set("residual", s.residual);
  r.set("smoothingP", s.smoothingP);  // +Infinity for a least-squares spline
  return r;
}

// fitGridSurface(u, v, values, dim, smoothing, relative, periodicU, periodicV) -> spline
//   u (n), v (m) strictly increasing; values n*m*dim, u-major; S >= 0, or S' when relative.
val fitGridSurface(const val& ju, const val& jv, const val& jvalues, int dim, double smoothing, bool relative,
                   bool periodicU, bool periodicV) {
  const std::vector<double> u = numbers(ju), v = numbers(jv), values = numbers(jvalues);
  if (dim < 1) return failure("fitGridSurface: dim must be >= 1");
  if (values.size() != u.size() * v.size() * size_t(dim))
    return failure("fitGridSurface: values has " + std::to_string(values.size()) +
                   " numbers, expected n*m*dim = " + std::to_string(u.size() * v.size() * size_t(dim)));
  if (!(smoothing >= 0) || !std::isfinite(smoothing))
    return failure("fitGridSurface: the smoothing factor must be finite and >= 0");
  bf::GridSurfaceFitOptions o;
  o.smoothing = smoothing;
  o.relativeSmoothing = relative;
  o.periodicU = periodicU;
  o.periodicV = periodicV;
  bf::Result<bf::BSplineSurface> fit = bf::fitGridSurface(u, v, values, dim, o);
  if (!fit) return failure("fitGridSurface: " + fit.message());
  return surfaceToVal(*fit);
}

// Sample parameter i of count in [begin, end] (both ends included).
double sampleAt(double begin, double end, int i, int count) {
  return count == 1 ? begin : begin + (end - begin) * double(i) / double(count - 1);
}

// evaluateSurfaceGrid(spline, nu, nv) -> {positions: Float32Array (nu*nv*3), normals: Float32Array
// (nu*nv*3, unit s_u x s_v, zero where singular), uv: Float32Array (nu*nv*2), indices: Uint32Array
// (triangles, 6 (nu-1)(nv-1))}.  Sample (i, j) is at index i*nv + j, at parameters evenly spaced over
// the domain, ends included; d = 1 is embedded as (u, v, z).
val evaluateSurfaceGrid(const val& spline, int nu, int nv) {
  bf::Result<bf::BSplineSurface> parsed = surfaceFromVal(spline);
  if (!parsed) return failure("evaluateSurfaceGrid: " + parsed.message());
  if (nu < 2 || nv < 2 || double(nu) * double(nv) > kMaxSamples)
    return failure("evaluateSurfaceGrid: nu and nv must be >= 2 with nu*nv <= " +
                   std::to_string(size_t(kMaxSamples)));
  const bf::BSplineSurface& s = *parsed;
  std::vector<float> positions, normals, uv;
  positions.reserve(size_t(nu) * nv * 3);
  normals.reserve(size_t(nu) * nv * 3);
  uv.reserve(size_t(nu) * nv * 2);
  for (int i = 0; i < nu; ++i) {
    const double u = sampleAt(s.uBegin(), s.uEnd(), i, nu);
    for (int j = 0; j < nv; ++j) {
      const double v = sampleAt(s.vBegin(), s.vEnd(), j, nv);
      const bf::SurfaceJet jet = bf::surfaceJet(s, u, v);
      Eigen::Vector3d n = jet.su.cross(jet.sv);
      const double length = n.norm();
      n = length > 0 && std::isfinite(length) ? Eigen::Vector3d(n / length) : Eigen::Vector3d::Zero();
      positions.insert(positions.end(), {float(jet.s.x()), float(jet.s.y()), float(jet.s.z())});
      normals.insert(normals.end(), {float(n.x()), float(n.y()), float(n.z())});
      uv.insert(uv.end(), {float(u), float(v)});
    }
  }
  std::vector<uint32_t> indices;
  indices.reserve(size_t(nu - 1) * (nv - 1) * 6);
  for (int i = 0; i + 1 < nu; ++i)
    for (int j = 0; j + 1 < nv; ++j) {
      const uint32_t a = uint32_t(i * nv + j), b = a + uint32_t(nv);
      indices.insert(indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  val r = success();
  r.set("positions", typedArrayCopy("Float32Array", positions));
  r.set("normals", typedArrayCopy("Float32Array", normals));
  r.set("uv", typedArrayCopy("Float32Array", uv));
  r.set("indices", typedArrayCopy("Uint32Array", indices));
  return r;
}

// isoLines(spline, countU, countV, samples) -> {points: Float32Array (3 per point), offsets:
// Uint32Array (countU + countV + 1), point index where each line starts; the last entry is the
// point count}.  Lines 0..countU-1 are u = const (evenly spaced over the u domain, ends included),
// each `samples` points along v; then countV lines v = const along u.
val isoLines(const val& spline, int countU, int countV, int samples) {
  bf::Result<bf::BSplineSurface> parsed = surfaceFromVal(spline);
  if (!parsed) return failure("isoLines: " + parsed.message());
  if (countU < 0 || countV < 0 || countU + countV < 1 || samples < 2 ||
      (double(countU) + countV) * samples > kMaxSamples)
    return failure(
        "isoLines: countU, countV must be >= 0 (not both 0) and samples >= 2, with (countU+countV)*samples "
        "<= " +
        std::to_string(size_t(kMaxSamples)));
  const bf::BSplineSurface& s = *parsed;
  std::vector<float> points;
  std::vector<uint32_t> offsets;
  points.reserve(size_t(countU + countV) * samples * 3);
  auto add = [&](double u, double v) {
    const Eigen::Vector3d p = bf::surfaceJet(s, u, v).s;
    points.insert(points.end(), {float(p.x()), float(p.y()), float(p.z())});
  };
  for (int a = 0; a < countU; ++a) {
    offsets.push_back(uint32_t(points.size() / 3));
    const double u = sampleAt(s.uBegin(), s.uEnd(), a, countU);
    for (int k = 0; k < samples; ++k) add(u, sampleAt(s.vBegin(), s.vEnd(), k, samples));
  }
  for (int b = 0; b < countV; ++b) {
    offsets.push_back(uint32_t(points.size() / 3));
    const double v = sampleAt(s.vBegin(), s.vEnd(), b, countV);
    for (int k = 0; k < samples; ++k) add(sampleAt(s.uBegin(), s.uEnd(), k, samples), v);
  }
  offsets.push_back(uint32_t(points.size() / 3));
  val r = success();
  r.set("points", typedArrayCopy("Float32Array", points));
  r.set("offsets", typedArrayCopy("Uint32Array", offsets));
  return r;
}

// evaluateSurfacePoints(spline, uv: Float64Array (2 per point)) -> {points: Float64Array (dim per
// point)}: the spline's own coordinates at each (u, v), in double precision, for checks.
val evaluateSurfacePoints(const val& spline, const val& juv) {
  bf::Result<bf::BSplineSurface> parsed = surfaceFromVal(spline);
  if (!parsed) return failure("evaluateSurfacePoints: " + parsed.message());
  const std::vector<double> uv = numbers(juv);
  if (uv.size() % 2 != 0 || !isFiniteVector(uv))
    return failure("evaluateSurfacePoints: uv must hold finite (u, v) pairs");
  std::vector<double> out;
  out.reserve(uv.size() / 2 * size_t(parsed->dim));
  for (size_t i = 0; i < uv.size(); i += 2) {
    const Eigen::VectorXd p = bf::evaluateSurface(*parsed, uv[i], uv[i + 1]);
    out.insert(out.end(), p.data(), p.data() + p.size());
  }
  val r = success();
  r.set("points", typedArrayCopy("Float64Array", out));
  return r;
}

// fitCurve(t, values, dim, weights, smoothing, relative, periodic) -> {degree, dim, periodic,
// knots: Float64Array, coefficients: Float64Array ((n-k-1) dim), residual, smoothingP}.
// t (m) strictly increasing, values m*dim point-major, weights m numbers or empty (all 1).
// Relative: S = S' L, L the length of the data polyline (of the graph (t, y) when d = 1), as
// `brainforest fit-curve --relative-smoothing`.
val fitCurve(const val& jt, const val& jvalues, int dim, const val& jweights, double smoothing, bool relative,
             bool periodic) {
  const std::vector<double> t = numbers(jt), values = numbers(jvalues), w = numbers(jweights);
  if (dim < 1) return failure("fitCurve: dim must be >= 1");
  if (values.size() != t.size() * size_t(dim))
    return failure("fitCurve: values has " + std::to_string(values.size()) +
                   " numbers, expected m*dim = " + std::to_string(t.size() * size_t(dim)));
  if (!w.empty() && w.size() != t.size())
    return failure("fitCurve: weights has " + std::to_string(w.size()) + " numbers for " +
                   std::to_string(t.size()) + " points");
  if (!(smoothing >= 0) || !std::isfinite(smoothing))
    return failure("fitCurve: the smoothing factor must be finite and >= 0");
  double s = smoothing;
  if (relative) s = smoothing * bf::dataPolylineLength(t, values, dim);
  bf::CurveFitOptions o;
  o.periodic = periodic;
  o.smoothing = s;
  bf::Result<bf::BSplineCurve> fit = bf::fitCurve(t, values, dim, w, o);
  if (!fit) return failure("fitCurve: " + fit.message());
  val r = success();
  r.set("degree", fit->degree);
  r.set("dim", fit->dim);
  r.set("periodic", fit->periodic);
  r.set("knots", typedArrayCopy("Float64Array", fit->knots));
  r.set("coefficients", typedArrayCopy("Float64Array", fit->coefficients));
  r.set("residual", fit->residual);
  r.set("smoothingP", fit->smoothingP);
  return r;
}

// evaluateCurve(knots, coefficients, degree, dim, periodic, t: Float64Array) -> {points:
// Float64Array (dim per parameter)}.
val evaluateCurve(const val& jknots, const val& jcoefficients, int degree, int dim, bool periodic,
                  const val& jt) {
  bf::BSplineCurve c;
  c.degree = degree;
  c.dim = dim;
  c.periodic = periodic;
  c.knots = numbers(jknots);
  c.coefficients = numbers(jcoefficients);
  if (degree < 1 || degree > 5) return failure("evaluateCurve: degree must be in 1..5");
  if (dim < 1) return failure("evaluateCurve: dim must be >= 1");
  if (std::string e = checkKnots(c.knots, degree, "curve.knots"); !e.empty())
    return failure("evaluateCurve: " + e);
  if (c.coefficients.size() != (c.knots.size() - degree - 1) * size_t(dim) || !isFiniteVector(c.coefficients))
    return failure("evaluateCurve: curve.coefficients must hold (n-k-1)*dim = " +
                   std::to_string((c.knots.size() - degree - 1) * size_t(dim)) + " finite numbers");
  const std::vector<double> t = numbers(jt);
  if (!isFiniteVector(t)) return failure("evaluateCurve: parameters must be finite");
  std::vector<double> out;
  out.reserve(t.size() * size_t(dim));
  for (double x : t) {
    const Eigen::VectorXd p = bf::evaluateCurve(c, x);
    out.insert(out.end(), p.data(), p.data() + p.size());
  }
  val r = success();
  r.set("points", typedArrayCopy("Float64Array", out));
  return r;
}

// approximateGridArea(u, v, values, dim) -> A_R of thesis IV-C (S = S' A_R), as a plain number
// (NaN on inconsistent sizes).
double approximateGridArea(const val& ju, const val& jv, const val& jvalues, int dim) {
  const std::vector<double> u = numbers(ju), v = numbers(jv), values = numbers(jvalues);
  if (dim < 1 || values.size() != u.size() * v.size() * size_t(dim))
    return std::numeric_limits<double>::quiet_NaN();
  return bf::approximateGridArea(u, v, values, dim);
}

}  // namespace

EMSCRIPTEN_BINDINGS(brainforest_splines) {
  emscripten::function("fitGridSurface", &fitGridSurface);
  emscripten::function("evaluateSurfaceGrid", &evaluateSurfaceGrid);
  emscripten::function("evaluateSurfacePoints", &evaluateSurfacePoints);
  emscripten::function("isoLines", &isoLines);
  emscripten::function("fitCurve", &fitCurve);
  emscripten::function("evaluateCurve", &evaluateCurve);
  emscripten::function("approximateGridArea", &approximateGridArea);
}
