// The accuracy table of the osculating-paraboloid curvatures (bf::principalCurvatures) against analytic
// truth, moved here from tests/native/test_features_curvature.cpp (it printed and asserted nothing; the
// acceptance tests there keep the bounds): for irregular (jittered, Delaunay-flipped) meshes of a sphere,
// cylinder, torus, ellipsoid and saddle at several resolutions, 1-3 rings and fit orders 2-4, with and
// without noise along the normal, the errors in percent of the local curvature scale, p50 / p95, and the
// k1 direction error in degrees (tests/native/feature_error_stats.h); then Hamann's fit without the normal
// refinement and with the refit, for the record.
//
// The second table, the fits (`curvature_accuracy fits`, or all tables by default): clean (jittered,
// Delaunay) and marching-cubes (0.4 mm cubes, tests/native/feature_meshes.h) tori R 15 r 5, ellipsoids
// 12-8-5 and spheres R 10, rings 1-4 (the CLI's neighbourhood: grown to 5 neighbours), for interpolating
// order 2 (Hamann) and 4, approximating order 2, auto (what it chose) and CGAL's degree-2 jet
// (Monge_via_jet_fitting, Cazals & Pouget 2005) on the same points (the vertex and the same neighbours):
// p95 of k1 (on the tori the meridian curvature 1/r), k2 and H in percent of the curvature scale, and the
// k1 direction in degrees; and, per mesh and rings, auto's H and k1 p95 over the better candidate's.
//
// Usage: build/native/tools/bench/curvature_accuracy [fits]
//        (cmake --build build/native --target curvature_accuracy)
#include <cstdio>
#include <cstdlib>
#include <utility>
#include <string>
#include <vector>

#include "feature_error_stats.h"
#include "feature_meshes.h"
#include "features/principal_curvatures.h"
#include "surfaces/mesh_adjacency.h"

#ifdef BF_WITH_CGAL_JET
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>
#endif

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

static PrincipalCurvatures fitted(const TestSurface& s, const MeshAdjacency& adj, int rings, CurvatureFit fit,
                                  int order) {
  CurvatureOptions o;
  o.neighbourhood.rings = rings;
  o.fit = fit;
  o.fitOrder = order;
  auto pc = principalCurvatures(s.mesh, adj, o);
  if (!pc) {
    std::fprintf(stderr, "curvature_accuracy: %s\n", pc.message().c_str());
    std::exit(1);
  }
  return std::move(*pc);
}

#ifdef BF_WITH_CGAL_JET
// CGAL's degree-2 jet (Monge degree 2) on the vertex and the neighbourhood ours fits, its normal turned to
// ours and the curvatures to our sign (convex positive); as tools/bench/cgal_jet_curvature.cpp.
static PrincipalCurvatures cgalJet(const TestSurface& s, const MeshAdjacency& adj, int rings) {
  typedef CGAL::Simple_cartesian<double> K;
  typedef CGAL::Monge_via_jet_fitting<K> Fitting;
  CurvatureOptions o;
  o.neighbourhood.rings = rings;
  const PrincipalCurvatures ours = fitted(s, adj, rings, CurvatureFit::kInterpolate, 2);  // for the normal's side
  NeighbourhoodCollector collector(s.mesh, adj, o.neighbourhood);
  std::vector<int> nb;
  std::vector<K::Point_3> pts;
  PrincipalCurvatures out = ours;
  for (size_t v = 0; v < s.mesh.vertices.size(); ++v) {
    collector.collect(static_cast<int>(v), nb);
    pts.clear();
    const Eigen::Vector3d& p = s.mesh.vertices[v];
    pts.emplace_back(p.x(), p.y(), p.z());
    for (int w : nb) pts.emplace_back(s.mesh.vertices[w].x(), s.mesh.vertices[w].y(), s.mesh.vertices[w].z());
    if (pts.size() < 6) continue;
    Fitting fit;
    const Fitting::Monge_form m = fit(pts.begin(), pts.end(), 2, 2);
    const K::Vector_3 n = m.normal_direction();
    const bool along = n.x() * ours.normal[3 * v] + n.y() * ours.normal[3 * v + 1] + n.z() * ours.normal[3 * v + 2] > 0;
    double a = along ? -m.principal_curvatures(0) : m.principal_curvatures(0);
    double b = along ? -m.principal_curvatures(1) : m.principal_curvatures(1);
    K::Vector_3 da = m.maximal_principal_direction(), db = m.minimal_principal_direction();
    if (a < b) std::swap(a, b), std::swap(da, db);
    out.k1[v] = a, out.k2[v] = b;
    out.direction1[3 * v] = da.x(), out.direction1[3 * v + 1] = da.y(), out.direction1[3 * v + 2] = da.z();
  }
  return out;
}
#endif

static void fitTable() {
  struct Mesh {
    std::string name;
    TestSurface s;
  };
  std::vector<Mesh> meshes;
  meshes.push_back({"torus 15/5 clean", torusSurface(15, 5, 300, 100)});
  meshes.push_back({"torus 15/5 MC 0.4", marchingCubesTorus(15, 5, 0.4)});
  meshes.push_back({"ellipsoid 12/8/5 clean", ellipsoidSurface(12, 8, 5, 50)});
  meshes.push_back({"ellipsoid 12/8/5 MC 0.4", marchingCubesEllipsoid(12, 8, 5, 0.4)});
  meshes.push_back({"sphere R10 clean", sphereSurface(10, 41)});
  meshes.push_back({"sphere R10 MC 0.4", marchingCubesEllipsoid(10, 10, 10, 0.4)});
  std::printf("\n| mesh | vertices | rings | fit | k1 p95 %% | k2 p95 %% | H p95 %% | dir p95 deg |\n|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> summary;
  for (const Mesh& m : meshes) {
    const MeshAdjacency adj = buildMeshAdjacency(m.s.mesh);
    for (int rings = 1; rings <= 4; ++rings) {
      struct Row {
        std::string fit;
        ErrorStats e;
      };
      std::vector<Row> rows;
      rows.push_back({"interpolate o2", curvatureErrors(m.s, adj, fitted(m.s, adj, rings, CurvatureFit::kInterpolate, 2), 0)});
      rows.push_back({"interpolate o4", curvatureErrors(m.s, adj, fitted(m.s, adj, rings, CurvatureFit::kInterpolate, 4), 0)});
      rows.push_back({"approximate", curvatureErrors(m.s, adj, fitted(m.s, adj, rings, CurvatureFit::kApproximate, 2), 0)});
      const PrincipalCurvatures a = fitted(m.s, adj, rings, CurvatureFit::kAuto, 2);
      rows.push_back({std::string("auto (") + (a.chosenFit == CurvatureFit::kApproximate ? "approximate" : "o4") + ")",
                      curvatureErrors(m.s, adj, a, 0)});
#ifdef BF_WITH_CGAL_JET
      rows.push_back({"CGAL jet d2", curvatureErrors(m.s, adj, cgalJet(m.s, adj, rings), 0)});
#endif
      for (const Row& r : rows)
        std::printf("| %s | %zu | %d | %s | %.3g | %.3g | %.3g | %.3g |\n", m.name.c_str(), m.s.mesh.vertices.size(), rings,
                    r.fit.c_str(), 100 * r.e.k1p95, 100 * r.e.k2p95, 100 * r.e.hp95, r.e.dirP95);
      const ErrorStats &o4 = rows[1].e, &ap = rows[2].e, &au = rows[3].e;
      char line[256];
      std::snprintf(line, sizeof line, "| %s | %d | %s | %.3f | %.3f | %.3f |", m.name.c_str(), rings, rows[3].fit.c_str(),
                    au.hp95 / std::min(o4.hp95, ap.hp95), au.k1p95 / std::min(o4.k1p95, ap.k1p95),
                    au.dirP95 / std::min(o4.dirP95, ap.dirP95));
      summary.push_back(line);
      std::fflush(stdout);
    }
  }
  std::printf("\nauto over the better of interpolate o4 and approximate (p95; <= 1: auto is as good):\n\n"
              "| mesh | rings | auto | H | k1 | dir |\n|---|---|---|---|---|---|\n");
  for (const std::string& l : summary) std::printf("%s\n", l.c_str());
}

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "fits") {
    fitTable();
    return 0;
  }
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
  fitTable();
  return 0;
}
