// The accuracy table of the osculating-paraboloid curvatures (bf::principalCurvatures) against analytic
// truth, moved here from tests/native/test_features_curvature.cpp (it printed and asserted nothing; the
// acceptance tests there keep the bounds): for irregular (jittered, Delaunay-flipped) meshes of a sphere,
// cylinder, torus, ellipsoid and saddle at several resolutions, 1-3 rings and fit orders 2-4, with and
// without noise along the normal, the errors in percent of the local curvature scale, p50 / p95, and the
// k1 direction error in degrees (tests/native/feature_error_stats.h); then Hamann's fit without the normal
// refinement and with the refit, for the record.
//
// Usage: build/native/tools/bench/curvature_accuracy   (cmake --build build/native --target curvature_accuracy)
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "feature_error_stats.h"
#include "feature_meshes.h"
#include "features/principal_curvatures.h"
#include "surfaces/mesh_adjacency.h"

using namespace bf;
using namespace bf::test;

static ErrorStats measure(const TestSurface& s, int rings, NormalRefinement refine = NormalRefinement::kGraph,
                          int order = 2) {
  const MeshAdjacency adj = buildMeshAdjacency(s.mesh);
  CurvatureOptions o;
  o.neighbourhood.rings = rings;
  o.normalRefinement = refine;
  o.fitOrder = order;
  auto pc = principalCurvatures(s.mesh, adj, o);
  if (!pc) {
    std::fprintf(stderr, "curvature_accuracy: %s\n", pc.message().c_str());
    std::exit(1);
  }
  return curvatureErrors(s, adj, *pc, rings + 1);
}

int main() {
  std::printf("| surface, vertices, rings, noise     |  verts |  k1 p50/p95   |  k2 p50/p95   |   H p50/p95   |   K p50/p95   | dir p50/p95 deg |\n");
  struct Case {
    std::string name;
    TestSurface s;
  };
  std::vector<Case> cases;
  cases.push_back({"sphere R10", sphereSurface(10, 20)});
  cases.push_back({"sphere R10", sphereSurface(10, 41)});
  cases.push_back({"sphere R10", sphereSurface(10, 82)});
  cases.push_back({"cylinder r5", cylinderSurface(5, 20, 80, 50)});
  cases.push_back({"torus 10/3", torusSurface(10, 3, 120, 36)});
  cases.push_back({"torus 10/3", torusSurface(10, 3, 240, 72)});
  cases.push_back({"ellipsoid 10/7/5", ellipsoidSurface(10, 7, 5, 41)});
  cases.push_back({"saddle a=10", heightFieldSurface([](double x, double y) { return (x * x - y * y) / 20; }, -5, 5, -5, 5, 30, 30)});
  cases.push_back({"saddle a=10", heightFieldSurface([](double x, double y) { return (x * x - y * y) / 20; }, -5, 5, -5, 5, 60, 60)});
  for (auto& c : cases) {
    const double h = meanEdgeLength(c.s.mesh);
    for (int rings : {1, 2, 3})
      for (int order : {2, 3, 4}) {
        char label[96];
        std::snprintf(label, sizeof label, "%s %zu r%d o%d", c.name.c_str(), c.s.mesh.vertices.size(), rings, order);
        printErrorRow(label, measure(c.s, rings, NormalRefinement::kGraph, order));
      }
    for (double noise : {0.01, 0.05}) {
      TestSurface noisy = c.s;
      addNormalNoise(noisy, noise * h, 7);
      for (int rings : {2, 3})
        for (int order : {2, 3, 4}) {
          char label[96];
          std::snprintf(label, sizeof label, "%s %zu r%d o%d noise %.0f%%h", c.name.c_str(), c.s.mesh.vertices.size(),
                        rings, order, 100 * noise);
          printErrorRow(label, measure(noisy, rings, NormalRefinement::kGraph, order));
        }
    }
  }
  // Hamann's fit without the normal refinement, for the record.
  const TestSurface sphere = sphereSurface(10, 41), torus = torusSurface(10, 3, 240, 72);
  printErrorRow("sphere 10K r2, no refinement", measure(sphere, 2, NormalRefinement::kNone));
  printErrorRow("sphere 10K r2, refit", measure(sphere, 2, NormalRefinement::kRefit));
  printErrorRow("torus 17K r2, no refinement", measure(torus, 2, NormalRefinement::kNone));
  printErrorRow("torus 17K r2, refit", measure(torus, 2, NormalRefinement::kRefit));
  return 0;
}
