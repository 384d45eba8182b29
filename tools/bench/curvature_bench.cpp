// Benchmark driver for tools/bench/curvature.py (not part of the product build):
//   curvature_bench generate sphere|torus|ellipsoid N OUT.obj TRUTH.bin [NOISE]
//       an irregular analytic mesh (tests/native/feature_meshes.h) and its
//       analytic k1, k2, d1 per vertex (float64: k1 k2 d1x d1y d1z per vertex);
//       NOISE > 0 moves every vertex along the analytic normal by Gaussian
//       noise of NOISE x the mean edge length (the truth stays that of the
//       noise-free point);
//   curvature_bench run MESH.obj RINGS RUNS OUT.bin [ORDER [MIN_NEIGHBOURS [FIT]]]
//       bf::principalCurvatures with fitOrder ORDER (default 2), FIT
//       interpolate (default), approximate or auto (CurvatureOptions::fit), and
//       neighbourhoods grown to MIN_NEIGHBOURS (default 5), RUNS times on this
//       thread, the vertices that fell back to a lower order counted (adjacency built
//       once, outside the timing, as for the CGAL peer); prints the median and
//       minimum wall seconds, the median CPU seconds of this thread (the time
//       it had a core: on a shared machine the wall time also counts waiting
//       for one) and the median throughputs in M vertices/s; writes
//       k1 k2 d1x d1y d1z per vertex; with auto, which fit it chose and the
//       noise it estimated (PrincipalCurvatures::chosenFit, noiseSigma);
//   curvature_bench bound KIND N NOISE RINGS MIN_NEIGHBOURS OUT.bin
//       the Cramér-Rao bound of H at every vertex of the mesh `generate` makes
//       with NOISE, for the neighbourhood of RINGS rings grown to
//       MIN_NEIGHBOURS (tests/native/curvature_bound.h): its standard
//       deviation in 1/mm, float64 per vertex.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include "curvature_bound.h"
#include "feature_meshes.h"
#include "features/principal_curvatures.h"
#include "io/obj_io.h"

using namespace bf;

static double threadCpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

static void writeDoubles(const std::string& path, const std::vector<double>& v) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
}

static test::TestSurface surface(const std::string& kind, int n) {
  return kind == "sphere"      ? test::sphereSurface(10, n)
         : kind == "torus"     ? test::torusSurface(10, 3, 10 * n / 3, n)
         : kind == "ellipsoid" ? test::ellipsoidSurface(10, 7, 5, n)
                               : test::TestSurface();
}

int main(int argc, char** argv) {
  if (argc == 8 && std::string(argv[1]) == "bound") {
    test::TestSurface s = surface(argv[2], std::stoi(argv[3]));
    if (s.mesh.vertices.empty()) return 2;
    const double sigma = std::stod(argv[4]) * test::meanEdgeLength(s.mesh);
    test::addNormalNoise(s, sigma, 7);
    NeighbourhoodOptions o;
    o.rings = std::stoi(argv[5]);
    o.minNeighbours = std::stoi(argv[6]);
    writeDoubles(argv[7], test::meanCurvatureBound(s, buildMeshAdjacency(s.mesh), o, sigma));
    std::printf("{\"vertices\": %zu, \"sigma\": %.6e}\n", s.mesh.vertices.size(), sigma);
    return 0;
  }
  if ((argc == 6 || argc == 7) && std::string(argv[1]) == "generate") {
    test::TestSurface s = surface(argv[2], std::stoi(argv[3]));
    if (s.mesh.vertices.empty()) return 2;
    if (argc == 7 && std::stod(argv[6]) > 0) test::addNormalNoise(s, std::stod(argv[6]) * test::meanEdgeLength(s.mesh), 7);
    if (!io::writeObjMesh(argv[4], s.mesh)) return 1;
    std::vector<double> t;
    for (size_t v = 0; v < s.mesh.vertices.size(); ++v) {
      const auto tr = s.truth(static_cast<int>(v));
      t.insert(t.end(), {tr.k1, tr.k2, tr.d1.x(), tr.d1.y(), tr.d1.z()});
    }
    writeDoubles(argv[5], t);
    std::printf("{\"vertices\": %zu}\n", s.mesh.vertices.size());
    return 0;
  }
  if (argc >= 6 && argc <= 9 && std::string(argv[1]) == "run") {
    auto mesh = io::readObj(argv[2]);
    if (!mesh) {
      std::fprintf(stderr, "%s\n", mesh.message().c_str());
      return 1;
    }
    const MeshAdjacency adj = buildMeshAdjacency(*mesh);
    CurvatureOptions o;
    o.neighbourhood.rings = std::stoi(argv[3]);
    o.fitOrder = argc >= 7 ? std::stoi(argv[6]) : 2;
    if (argc >= 8) o.neighbourhood.minNeighbours = std::stoi(argv[7]);
    const std::string fit = argc == 9 ? argv[8] : "interpolate";
    o.fit = fit == "approximate" ? CurvatureFit::kApproximate : fit == "auto" ? CurvatureFit::kAuto : CurvatureFit::kInterpolate;
    const int runs = std::max(1, std::stoi(argv[4]));
    std::vector<double> seconds, cpu;
    PrincipalCurvatures pc;
    for (int r = 0; r < runs; ++r) {
      const double c0 = threadCpuSeconds();
      const auto t0 = std::chrono::steady_clock::now();
      auto res = principalCurvatures(*mesh, adj, o);
      if (!res) {
        std::fprintf(stderr, "%s\n", res.message().c_str());
        return 1;
      }
      seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      cpu.push_back(threadCpuSeconds() - c0);
      pc = std::move(*res);
    }
    std::sort(seconds.begin(), seconds.end());
    std::sort(cpu.begin(), cpu.end());
    std::vector<double> out;
    for (size_t v = 0; v < mesh->vertices.size(); ++v)
      out.insert(out.end(), {pc.k1[v], pc.k2[v], pc.direction1[3 * v], pc.direction1[3 * v + 1], pc.direction1[3 * v + 2]});
    writeDoubles(argv[5], out);
    int lowerOrder = 0, noFit = 0;
    for (std::uint8_t f : pc.flags) lowerOrder += (f & kCurvatureLowerOrder) != 0, noFit += (f & kCurvatureNoFit) != 0;
    const double median = seconds[seconds.size() / 2], cpuMedian = cpu[cpu.size() / 2];
    const double nv = static_cast<double>(mesh->vertices.size());
    std::printf(
        "{\"median_s\": %.6f, \"min_s\": %.6f, \"cpu_median_s\": %.6f, \"runs\": %d, \"vertices\": %zu, "
        "\"mvps\": %.3f, \"cpu_mvps\": %.3f, \"order\": %d, \"lower_order\": %d, \"no_fit\": %d, \"chosen\": \"%s\", \"noise_sigma\": %.3e}\n",
        median, seconds.front(), cpuMedian, runs, mesh->vertices.size(), nv / median / 1e6, nv / cpuMedian / 1e6,
        o.fitOrder, lowerOrder, noFit, pc.chosenFit == CurvatureFit::kApproximate ? "approximate" : "interpolate",
        pc.noiseSigma);
    return 0;
  }
  std::fprintf(
      stderr,
      "usage: curvature_bench generate KIND N OUT.obj TRUTH.bin [NOISE] | run MESH.obj RINGS RUNS OUT.bin "
      "[ORDER [MIN_NEIGHBOURS [FIT]]] | bound KIND N NOISE RINGS MIN_NEIGHBOURS OUT.bin\n");
  return 2;
}
