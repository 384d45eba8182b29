// Native side of tools/bench/curvature_wasm.mjs (not part of the product build; the script
// compiles it with g++ against build/native's libraries, like curvature.py does curvature_bench):
//   features_bench MESH.ply RINGS RUNS
// reads the mesh once, then runs bf::surfaceFeatures (the same call as the WASM computeCurvature
// and `brainforest curvature`) RUNS times and prints the median seconds of the feature stage alone.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "features/surface_features.h"
#include "io/ply_io.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: features_bench MESH.ply RINGS RUNS\n");
    return 2;
  }
  auto mesh = bf::io::readPly(argv[1]);
  if (!mesh) {
    std::fprintf(stderr, "%s\n", mesh.message().c_str());
    return 1;
  }
  bf::SurfaceFeatureOptions options;
  options.curvature.neighbourhood.rings = std::stoi(argv[2]);
  const int runs = std::max(1, std::stoi(argv[3]));
  std::vector<double> times;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    auto f = bf::surfaceFeatures(*mesh, options);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (!f) {
      std::fprintf(stderr, "%s\n", f.message().c_str());
      return 1;
    }
  }
  std::sort(times.begin(), times.end());
  std::printf("%.6f\n", times[times.size() / 2]);
  return 0;
}
