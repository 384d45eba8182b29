// Benchmark of the core grid smoothing fit (shared/splines/grid_surface_fit,
// FITPACK regrid/parsur equivalent) without process start or JSON: the grid
// is read once, then fitGridSurface runs `--runs N` times in-process.
// Prints one JSON line: median and minimum wall time of the fit, its knots and
// residual, the process's peak resident memory, and the peak the fits add on
// top of the loaded data (Linux: the high-water mark is reset through
// /proc/self/clear_refs before the first fit; null where that is refused).  Driven by tools/bench/splines.py, which times
// scipy's RectBivariateSpline in the same invocation.
//
// Usage: spline_fit_bench GRID.json (--smoothing S | --relative-smoothing S') [--runs N]
//        [--periodic-u] [--periodic-v]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "core/json.h"
#include "io/file_io.h"
#include "splines/grid_surface_fit.h"

namespace {

// VmHWM / VmRSS of this process in KiB (0 where /proc is unavailable).
long statusKiB(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const size_t len = std::strlen(key);
  while (std::getline(in, line))
    if (line.compare(0, len, key) == 0) return std::atol(line.c_str() + len + 1);
  return 0;
}

bool resetPeakMemory() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  return static_cast<bool>(out);
}

int usage() {
  std::fputs("usage: spline_fit_bench GRID.json (--smoothing S | --relative-smoothing S') [--runs N]"
             " [--periodic-u] [--periodic-v]\n",
             stderr);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string path = argv[1];
  bf::GridSurfaceFitOptions options;
  int runs = 5;
  bool haveS = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--smoothing" || a == "--relative-smoothing") && i + 1 < argc) {
      options.smoothing = std::atof(argv[++i]);
      options.relativeSmoothing = a == "--relative-smoothing";
      haveS = true;
    } else if (a == "--runs" && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--periodic-u") {
      options.periodicU = true;
    } else if (a == "--periodic-v") {
      options.periodicV = true;
    } else {
      return usage();
    }
  }
  if (!haveS) return usage();

  std::vector<double> u, v, values;
  int dim = 0;
  {
    auto text = bf::io::readTextFile(path);
    if (!text) return std::fprintf(stderr, "spline_fit_bench: %s\n", text.message().c_str()), 1;
    auto json = bf::parseJson(*text);
    if (!json || !json->isObject() || !json->find("u") || !json->find("v") || !json->find("values"))
      return std::fprintf(stderr, "spline_fit_bench: %s: not a GRID.json\n", path.c_str()), 1;
    for (const auto& x : json->find("u")->asArray()) u.push_back(x.asNumber());
    for (const auto& x : json->find("v")->asArray()) v.push_back(x.asNumber());
    for (const auto& row : json->find("values")->asArray())
      for (const auto& p : row.asArray()) {
        if (p.isNumber()) {
          dim = 1;
          values.push_back(p.asNumber());
        } else {
          dim = static_cast<int>(p.size());
          for (const auto& c : p.asArray()) values.push_back(c.asNumber());
        }
      }
  }  // the parsed JSON is freed before memory is measured
#ifdef __GLIBC__
  malloc_trim(0);  // hand the parser's memory back so that the baseline is the data alone
#endif

  const bool peakReset = resetPeakMemory();
  const long baseline = statusKiB("VmRSS:");
  std::vector<double> seconds;
  bf::BSplineSurface last;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    auto fit = bf::fitGridSurface(u, v, values, dim, options);
    const auto t1 = std::chrono::steady_clock::now();
    if (!fit) return std::fprintf(stderr, "spline_fit_bench: %s: %s\n", path.c_str(), fit.message().c_str()), 1;
    seconds.push_back(std::chrono::duration<double>(t1 - t0).count());
    last = std::move(*fit);
  }
  const long peak = statusKiB("VmHWM:");
  std::vector<double> sorted = seconds;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted.size() % 2 ? sorted[sorted.size() / 2]
                                          : 0.5 * (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]);
  bf::Json out = bf::Json::object();
  out.set("runs", runs)
      .set("median_s", median)
      .set("min_s", sorted.front())
      .set("dim", dim)
      .set("knots_u", static_cast<double>(last.knotsU.size()))
      .set("knots_v", static_cast<double>(last.knotsV.size()))
      .set("residual", last.residual)
      .set("smoothing_p", std::isfinite(last.smoothingP) ? bf::Json(last.smoothingP) : bf::Json())
      .set("peak_rss_mib", peak / 1024.0)
      .set("fit_peak_extra_mib", peakReset ? (peak - baseline) / 1024.0 : bf::Json());
  std::printf("%s\n", out.dump().c_str());
  return 0;
}
