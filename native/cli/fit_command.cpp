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
#include "splines/fit_input_json.h"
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
  auto text = io::readJsonFile(path);
  if (!text) return fail("fit-surface: " + text.message());
  auto grid = parseGridJson(*text, path);
  if (!grid) return fail("fit-surface: " + grid.message());
  GridSurfaceFitOptions o;
  o.smoothing = *s;
  o.relativeSmoothing = relative;
  o.periodicU = grid->periodicU;
  o.periodicV = grid->periodicV;
  auto fit = fitGridSurface(grid->u, grid->v, grid->values, grid->dim, o);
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
  auto text = io::readJsonFile(path);
  if (!text) return fail("fit-curve: " + text.message());
  auto input = parsePointsJson(*text, path);
  if (!input) return fail("fit-curve: " + input.message());
  std::vector<double> values = std::move(input->values), t = std::move(input->t);
  const int dim = input->dim;
  if (t.empty()) {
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
  const double length = dataPolylineLength(t, values, dim);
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
