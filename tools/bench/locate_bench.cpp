// locate_bench: the core of `brainforest locate` without process start or CSV I/O, on ONE thread:
// reads a model (model.json + model.geometry.bin beside it) and points (raw little-endian float64,
// x y z per point), builds the PointLocator, then locates every point --runs times in a plain loop
// (no parallelFor, so one core whatever the machine has).  Prints one JSON line: load_s (parse),
// build_s (locator), median_s / min_s of the locate passes, inside, peak_extra_mib (the peak
// resident memory the locator and the pass add to the loaded model and points, the kernel's
// high-water mark reset through /proc/self/clear_refs), and with --out writes the answers (int32
// element per point, then float64 u v w per point; NaN where element is 0) for comparison with the
// WASM run.  Driven by tools/bench/locate.py.
//
// usage: locate_bench MODEL.json POINTS.f64 [--runs N] [--out ANSWERS.bin]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/json.h"
#include "elements/model_files.h"
#include "elements/point_location.h"

namespace {

bool readFile(const std::string& path, std::string& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::ostringstream s;
  s << f.rdbuf();
  out = s.str();
  return true;
}

long statusKib(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const size_t n = std::strlen(key);
  while (std::getline(f, line))
    if (line.compare(0, n, key) == 0) return std::atol(line.c_str() + n);
  return 0;
}

bool resetPeak() {
  std::ofstream f("/proc/self/clear_refs");
  if (!f) return false;
  f << "5";
  return static_cast<bool>(f);
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int fail(const std::string& m) {
  std::fprintf(stderr, "locate_bench: %s\n", m.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return fail("usage: locate_bench MODEL.json POINTS.f64 [--runs N] [--out ANSWERS.bin]");
  const std::string modelPath = argv[1], pointsPath = argv[2];
  int runs = 3;
  std::string outPath;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc)
      runs = std::max(1, std::atoi(argv[++i]));
    else if (a == "--out" && i + 1 < argc)
      outPath = argv[++i];
    else
      return fail("unknown argument '" + a + "'");
  }
  const size_t slash = modelPath.find_last_of('/');
  const std::string geometryPath =
      (slash == std::string::npos ? std::string() : modelPath.substr(0, slash + 1)) + "model.geometry.bin";
  std::string json, geometry, raw;
  if (!readFile(modelPath, json)) return fail("cannot read " + modelPath);
  if (!readFile(geometryPath, geometry)) return fail("cannot read " + geometryPath);
  if (!readFile(pointsPath, raw) || raw.size() % 24 != 0)
    return fail(pointsPath + ": expected float64 x y z triples");
  std::vector<Eigen::Vector3d> points(raw.size() / 24);
  for (size_t i = 0; i < points.size(); ++i) std::memcpy(points[i].data(), raw.data() + 24 * i, 24);
  raw.clear();
  raw.shrink_to_fit();

  auto t0 = std::chrono::steady_clock::now();
  auto model = bf::parseModel(json, modelPath, geometry, geometryPath);
  if (!model) return fail(model.message());
  const double loadS = seconds(t0);
  json.clear();
  json.shrink_to_fit();
  geometry.clear();
  geometry.shrink_to_fit();

  std::vector<bf::Location> found(points.size());
  const long base = statusKib("VmRSS:");
  const bool peakOk = resetPeak();
  t0 = std::chrono::steady_clock::now();
  const bf::PointLocator locator(*model);
  const double buildS = seconds(t0);
  std::vector<double> times;
  for (int r = 0; r < runs; ++r) {
    t0 = std::chrono::steady_clock::now();
    for (size_t i = 0; i < points.size(); ++i) found[i] = locator.locate(points[i]);
    times.push_back(seconds(t0));
  }
  const double peakExtra = peakOk ? (statusKib("VmHWM:") - base) / 1024.0 : std::nan("");
  long long inside = 0;
  for (const auto& f : found) inside += f.element != 0;
  std::sort(times.begin(), times.end());
  const double median = runs % 2 ? times[runs / 2] : 0.5 * (times[runs / 2 - 1] + times[runs / 2]);

  if (!outPath.empty()) {
    std::ofstream out(outPath, std::ios::binary);
    for (const auto& f : found) {
      const std::int32_t e = f.element;
      out.write(reinterpret_cast<const char*>(&e), 4);
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const auto& f : found)
      for (int d = 0; d < 3; ++d) {
        const double x = f.element ? f.local[d] : nan;
        out.write(reinterpret_cast<const char*>(&x), 8);
      }
    if (!out) return fail("cannot write " + outPath);
  }
  bf::Json j = bf::Json::object();
  j.set("points", static_cast<double>(points.size()))
      .set("elements", static_cast<double>(model->elements.size()))
      .set("runs", runs)
      .set("load_s", loadS)
      .set("build_s", buildS)
      .set("median_s", median)
      .set("min_s", times.front())
      .set("inside", inside)
      .set("peak_extra_mib", std::isfinite(peakExtra) ? bf::Json(peakExtra) : bf::Json());
  std::printf("%s\n", j.dump().c_str());
  return 0;
}
