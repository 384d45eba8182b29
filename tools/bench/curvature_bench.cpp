// Benchmark driver for tools/bench/curvature.py (not part of the product build):
//   curvature_bench generate sphere|torus|ellipsoid N OUT.obj TRUTH.bin
//       an irregular analytic mesh (tests/native/feature_meshes.h) and its
//       analytic k1, k2, d1 per vertex (float64: k1 k2 d1x d1y d1z per vertex);
//   curvature_bench run MESH.obj RINGS RUNS OUT.bin
//       bf::principalCurvatures RUNS times (adjacency built once, outside the
//       timing, as for the CGAL peer); prints the median seconds; writes
//       k1 k2 d1x d1y d1z per vertex.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "feature_meshes.h"
#include "features/principal_curvatures.h"
#include "io/obj_io.h"

using namespace bf;

static void writeDoubles(const std::string& path, const std::vector<double>& v) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
}

int main(int argc, char** argv) {
  if (argc == 6 && std::string(argv[1]) == "generate") {
    const std::string kind = argv[2];
    const int n = std::stoi(argv[3]);
    test::TestSurface s = kind == "sphere"      ? test::sphereSurface(10, n)
                          : kind == "torus"     ? test::torusSurface(10, 3, 10 * n / 3, n)
                          : kind == "ellipsoid" ? test::ellipsoidSurface(10, 7, 5, n)
                                                : test::TestSurface();
    if (s.mesh.vertices.empty()) return 2;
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
  if (argc == 6 && std::string(argv[1]) == "run") {
    auto mesh = io::readObj(argv[2]);
    if (!mesh) {
      std::fprintf(stderr, "%s\n", mesh.message().c_str());
      return 1;
    }
    const MeshAdjacency adj = buildMeshAdjacency(*mesh);
    CurvatureOptions o;
    o.neighbourhood.rings = std::stoi(argv[3]);
    const int runs = std::stoi(argv[4]);
    std::vector<double> seconds;
    PrincipalCurvatures pc;
    for (int r = 0; r < runs; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      auto res = principalCurvatures(*mesh, adj, o);
      seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      pc = std::move(*res);
    }
    std::sort(seconds.begin(), seconds.end());
    std::vector<double> out;
    for (size_t v = 0; v < mesh->vertices.size(); ++v)
      out.insert(out.end(), {pc.k1[v], pc.k2[v], pc.direction1[3 * v], pc.direction1[3 * v + 1], pc.direction1[3 * v + 2]});
    writeDoubles(argv[5], out);
    std::printf("{\"median_s\": %.6f, \"vertices\": %zu}\n", seconds[seconds.size() / 2], mesh->vertices.size());
    return 0;
  }
  std::fprintf(stderr, "usage: curvature_bench generate KIND N OUT.obj TRUTH.bin | run MESH.obj RINGS RUNS OUT.bin\n");
  return 2;
}
