// `brainforest fit-surface` and `brainforest fit-curve`: smoothing B-spline
// fits of a data grid (FITPACK regrid equivalent, shared/splines/
// grid_surface_fit) or of a point sequence (curfit/percur/parcur/clocur
// equivalent, shared/splines/curve_fit), written as SPLINE.json
// (docs/formats.md).  Thesis Chapter IV-C/IV-D.
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "cli/args.h"
#include "cli/commands.h"
#include "core/json.h"
#include "io/file_io.h"
#include "splines/curve_fit.h"
#include "splines/grid_surface_fit.h"

namespace bf::cli {
namespace {

const char* kFitSurfaceUsage =
    "usage: brainforest fit-surface --grid GRID.json (--smoothing S | --relative-smoothing S') --out SPLINE.json\n"
    "Bicubic smoothing spline of a grid (Dierckx's regrid; parsur for d > 1, periodic in u and/or v\n"
    "with \"periodic_u\"/\"periodic_v\": true in GRID.json): knots are added until the least-squares\n"
    "spline has F <= S, then p is found with F(p) = S.  S' = S / A_R (thesis IV-C).\n";
const char* kFitCurveUsage =
    "usage: brainforest fit-curve --points PTS.json [--periodic] (--smoothing S | --relative-smoothing S')\n"
    "                             --out SPLINE.json\n"
    "Cubic smoothing spline of a point sequence (Dierckx's curfit/percur/parcur/clocur).\n"
    "Without \"t\" the points are parameterised by chord length (periodic: the first point is\n"
    "appended to close the curve).  S' = S / L with L the length of the data polyline.\n";

std::string at(const std::string& path, const std::string& place, const std::string& problem) {
  return path + ": " + place + ": " + problem;
}

Result<Json> readJson(const std::string& path) {
  auto text = io::readTextFile(path);
  if (!text) return Result<Json>::fail(text.message());
  auto json = parseJson(*text);
  if (!json) return Result<Json>::fail(path + ": " + json.message());
  if (!json->isObject()) return Result<Json>::fail(path + ": the top level must be a JSON object");
  return json;
}

// A number array under `key` (place names the key for messages).
Result<std::vector<double>> numberArray(const Json& j, const std::string& path, const std::string& place) {
  if (!j.isArray()) return Result<std::vector<double>>::fail(at(path, place, "expected an array of numbers"));
  std::vector<double> out;
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].isNumber() || !std::isfinite(j[i].asNumber()))
      return Result<std::vector<double>>::fail(at(path, place + "[" + std::to_string(i) + "]", "expected a finite number"));
    out.push_back(j[i].asNumber());
  }
  return out;
}

// One data value: a number (d = 1) or an array of d numbers; dim is fixed by the first value.
Status appendValue(const Json& j, const std::string& path, const std::string& place, int& dim, std::vector<double>& out) {
  if (j.isNumber()) {
    if (dim == 0) dim = 1;
    if (dim != 1) return Status::fail(at(path, place, "expected an array of " + std::to_string(dim) + " numbers"));
    if (!std::isfinite(j.asNumber())) return Status::fail(at(path, place, "expected a finite number"));
    out.push_back(j.asNumber());
    return Status::ok();
  }
  if (!j.isArray() || j.size() == 0) return Status::fail(at(path, place, "expected a number or an array of numbers"));
  if (dim == 0) dim = static_cast<int>(j.size());
  if (static_cast<int>(j.size()) != dim)
    return Status::fail(at(path, place, "has " + std::to_string(j.size()) + " coordinates, expected " + std::to_string(dim)));
  for (size_t d = 0; d < j.size(); ++d) {
    if (!j[d].isNumber() || !std::isfinite(j[d].asNumber()))
      return Status::fail(at(path, place + "[" + std::to_string(d) + "]", "expected a finite number"));
    out.push_back(j[d].asNumber());
  }
  return Status::ok();
}

Result<double> smoothingOption(const Args& args, bool& relative, const char* usage, const char* command) {
  const bool hasS = args.has("smoothing"), hasR = args.has("relative-smoothing");
  if (hasS == hasR)
    return Result<double>::fail(std::string(command) + ": give exactly one of --smoothing S and --relative-smoothing S'\n" + usage);
  relative = hasR;
  auto s = args.number(hasR ? "relative-smoothing" : "smoothing", 0.0);
  if (!s) return Result<double>::fail(std::string(command) + ": " + s.message());
  if (*s < 0.0) return Result<double>::fail(std::string(command) + ": the smoothing factor must be >= 0");
  return *s;
}

Json pValue(double p) { return std::isfinite(p) ? Json(p) : Json(); }

int writeOutput(const std::string& out, const Json& j, const char* command) {
  if (Status s = io::writeFileAtomic(out, j.dump(1) + "\n"); !s) return fail(std::string(command) + ": " + s.message());
  return 0;
}

}  // namespace

int runFitSurface(const Argv& argv) {
  auto args = Args::parse(argv, {"grid", "smoothing", "relative-smoothing", "out"}, {"help"});
  if (!args) return fail("fit-surface: " + args.message() + "\n" + kFitSurfaceUsage);
  if (args->has("help")) {
    std::fputs(kFitSurfaceUsage, stdout);
    return 0;
  }
  if (!args->has("grid") || !args->has("out")) return fail(std::string("fit-surface: --grid and --out are required\n") + kFitSurfaceUsage);
  bool relative = false;
  auto s = smoothingOption(*args, relative, kFitSurfaceUsage, "fit-surface");
  if (!s) return fail(s.message());
  const std::string path = args->get("grid");
  auto json = readJson(path);
  if (!json) return fail("fit-surface: " + json.message());
  const Json* ju = json->find("u");
  const Json* jv = json->find("v");
  const Json* jz = json->find("values");
  if (!ju || !jv || !jz) return fail("fit-surface: " + at(path, "top level", "needs the keys \"u\", \"v\" and \"values\""));
  auto u = numberArray(*ju, path, "key \"u\"");
  if (!u) return fail("fit-surface: " + u.message());
  auto v = numberArray(*jv, path, "key \"v\"");
  if (!v) return fail("fit-surface: " + v.message());
  if (!jz->isArray() || jz->size() != u->size())
    return fail("fit-surface: " + at(path, "key \"values\"", "expected " + std::to_string(u->size()) + " rows (one per u)"));
  std::vector<double> values;
  int dim = 0;
  for (size_t i = 0; i < jz->size(); ++i) {
    const Json& row = (*jz)[i];
    const std::string place = "key \"values\"[" + std::to_string(i) + "]";
    if (!row.isArray() || row.size() != v->size())
      return fail("fit-surface: " + at(path, place, "expected " + std::to_string(v->size()) + " values (one per v)"));
    for (size_t j = 0; j < row.size(); ++j)
      if (Status st = appendValue(row[j], path, place + "[" + std::to_string(j) + "]", dim, values); !st)
        return fail("fit-surface: " + st.message());
  }
  GridSurfaceFitOptions o;
  o.smoothing = *s;
  o.relativeSmoothing = relative;
  // parsur's periodic options (docs/formats.md GRID.json).
  for (auto [key, target] : {std::pair<const char*, bool*>{"periodic_u", &o.periodicU}, {"periodic_v", &o.periodicV}}) {
    const Json* flag = json->find(key);
    if (!flag) continue;
    if (!flag->isBool()) return fail("fit-surface: " + at(path, std::string("key \"") + key + "\"", "expected true or false"));
    *target = flag->asBool();
  }
  auto fit = fitGridSurface(*u, *v, values, dim, o);
  if (!fit) return fail("fit-surface: " + path + ": " + fit.message());
  Json out = Json::object();
  Json degree = Json::array();
  degree.push(fit->degreeU).push(fit->degreeV);
  out.set("degree", degree)
      .set("knots_u", Json::numbers(fit->knotsU.begin(), fit->knotsU.end()))
      .set("knots_v", Json::numbers(fit->knotsV.begin(), fit->knotsV.end()))
      .set("periodic_u", fit->periodicU)
      .set("periodic_v", fit->periodicV)
      .set("dim", fit->dim)
      .set("coefficients", Json::numbers(fit->coefficients.begin(), fit->coefficients.end()))
      .set("residual", fit->residual)
      .set("smoothing_p", pValue(fit->smoothingP));
  return writeOutput(args->get("out"), out, "fit-surface");
}

int runFitCurve(const Argv& argv) {
  auto args = Args::parse(argv, {"points", "smoothing", "relative-smoothing", "out"}, {"help", "periodic"});
  if (!args) return fail("fit-curve: " + args.message() + "\n" + kFitCurveUsage);
  if (args->has("help")) {
    std::fputs(kFitCurveUsage, stdout);
    return 0;
  }
  if (!args->has("points") || !args->has("out")) return fail(std::string("fit-curve: --points and --out are required\n") + kFitCurveUsage);
  bool relative = false;
  auto s = smoothingOption(*args, relative, kFitCurveUsage, "fit-curve");
  if (!s) return fail(s.message());
  const bool periodic = args->has("periodic");
  const std::string path = args->get("points");
  auto json = readJson(path);
  if (!json) return fail("fit-curve: " + json.message());
  const Json* jp = json->find("points");
  if (!jp || !jp->isArray()) return fail("fit-curve: " + at(path, "key \"points\"", "missing or not an array"));
  std::vector<double> values;
  int dim = 0;
  for (size_t i = 0; i < jp->size(); ++i)
    if (Status st = appendValue((*jp)[i], path, "key \"points\"[" + std::to_string(i) + "]", dim, values); !st)
      return fail("fit-curve: " + st.message());
  const size_t m = jp->size();
  std::vector<double> t;
  if (const Json* jt = json->find("t")) {
    auto tv = numberArray(*jt, path, "key \"t\"");
    if (!tv) return fail("fit-curve: " + tv.message());
    if (tv->size() != m)
      return fail("fit-curve: " + at(path, "key \"t\"", "has " + std::to_string(tv->size()) + " numbers for " + std::to_string(m) + " points"));
    t = *tv;
  } else {
    if (m == 0) return fail("fit-curve: " + at(path, "key \"points\"", "is empty"));
    // Chord length; a periodic curve is closed by appending its first point.
    if (periodic) values.insert(values.end(), values.begin(), values.begin() + dim);
    const size_t count = values.size() / dim;
    t.push_back(0.0);
    for (size_t i = 1; i < count; ++i) {
      double d2 = 0.0;
      for (int d = 0; d < dim; ++d) {
        const double e = values[i * dim + d] - values[(i - 1) * dim + d];
        d2 += e * e;
      }
      t.push_back(t.back() + std::sqrt(d2));
    }
  }
  // S' is relative to the length L of the data polyline (graph (t, y) when d = 1).
  double length = 0.0;
  for (size_t i = 1; i < t.size(); ++i) {
    double d2 = dim == 1 ? (t[i] - t[i - 1]) * (t[i] - t[i - 1]) : 0.0;
    for (int d = 0; d < dim; ++d) {
      const double e = values[i * dim + d] - values[(i - 1) * dim + d];
      d2 += e * e;
    }
    length += std::sqrt(d2);
  }
  CurveFitOptions o;
  o.periodic = periodic;
  o.smoothing = relative ? *s * length : *s;
  auto fit = fitCurve(t, values, dim, {}, o);
  if (!fit) return fail("fit-curve: " + path + ": " + fit.message());
  Json out = Json::object();
  out.set("degree", fit->degree)
      .set("periodic", fit->periodic)
      .set("knots", Json::numbers(fit->knots.begin(), fit->knots.end()))
      .set("dim", fit->dim)
      .set("coefficients", Json::numbers(fit->coefficients.begin(), fit->coefficients.end()))
      .set("residual", fit->residual)
      .set("smoothing_p", pValue(fit->smoothingP));
  return writeOutput(args->get("out"), out, "fit-curve");
}

}  // namespace bf::cli
