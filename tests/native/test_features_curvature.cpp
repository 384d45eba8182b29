// Accuracy of the osculating-paraboloid curvatures (shared/features/
// principal_curvatures.cpp) against analytic truth on irregular
// (jittered, Delaunay-flipped) meshes of a sphere, cylinder, torus, ellipsoid
// and saddle, at several resolutions, with and without noise; robustness at
// low valence, boundaries and degenerate triangles; shape metrics and angle
// deficit (shape_metrics.cpp, angle_deficit.cpp).  Thesis Chapter III-B/C.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "feature_error_stats.h"
#include "feature_meshes.h"
#include "features/angle_deficit.h"
#include "features/principal_curvatures.h"
#include "features/shape_metrics.h"
#include "features/surface_features.h"
#include "surfaces/mesh_adjacency.h"

namespace {

using namespace bf;
using namespace bf::test;

ErrorStats measure(const TestSurface& s, int rings, NormalRefinement refine = NormalRefinement::kGraph) {
  const MeshAdjacency adj = buildMeshAdjacency(s.mesh);
  CurvatureOptions o;
  o.neighbourhood.rings = rings;
  o.normalRefinement = refine;
  auto pc = principalCurvatures(s.mesh, adj, o);
  EXPECT_TRUE(pc) << pc.message();
  return curvatureErrors(s, adj, *pc, rings + 1);
}

// The table in the report: errors in percent of the local curvature scale,
// p50 / p95, directions in degrees.  Prints; the acceptance tests follow.
TEST(FeatureCurvature, AccuracyTable) {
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
    for (int rings : {1, 2, 3}) {
      char label[96];
      std::snprintf(label, sizeof label, "%s %zu r%d", c.name.c_str(), c.s.mesh.vertices.size(), rings);
      printErrorRow(label, measure(c.s, rings));
    }
    for (double noise : {0.01, 0.05}) {
      TestSurface noisy = c.s;
      addNormalNoise(noisy, noise * h, 7);
      for (int rings : {2, 3}) {
        char label[96];
        std::snprintf(label, sizeof label, "%s %zu r%d noise %.0f%%h", c.name.c_str(), c.s.mesh.vertices.size(), rings,
                      100 * noise);
        printErrorRow(label, measure(noisy, rings));
      }
    }
  }
  // Hamann's fit without the normal refinement, for the record.
  const TestSurface sphere = sphereSurface(10, 41), torus = torusSurface(10, 3, 240, 72);
  printErrorRow("sphere 10K r2, no refinement", measure(sphere, 2, NormalRefinement::kNone));
  printErrorRow("sphere 10K r2, refit", measure(sphere, 2, NormalRefinement::kRefit));
  printErrorRow("torus 17K r2, no refinement", measure(torus, 2, NormalRefinement::kNone));
  printErrorRow("torus 17K r2, refit", measure(torus, 2, NormalRefinement::kRefit));
}

// Acceptance: sphere of radius 10 mm, ~10K vertices, 2 rings.
TEST(FeatureCurvature, SphereMeanAndGaussianWithinAcceptance) {
  const TestSurface s = sphereSurface(10, 41);
  ASSERT_NEAR(static_cast<double>(s.mesh.vertices.size()), 10000, 500);
  const ErrorStats e = measure(s, 2);
  EXPECT_LE(e.hp95, 0.005);
  EXPECT_LE(e.kp95, 0.01);
  EXPECT_EQ(e.vertices, static_cast<int>(s.mesh.vertices.size()));
}

TEST(FeatureCurvature, TorusDirectionsWithinFiveDegrees) {
  const TestSurface s = torusSurface(10, 3, 240, 72);
  const ErrorStats e = measure(s, 2);
  EXPECT_GT(e.directionVertices, 0.9 * s.mesh.vertices.size());
  EXPECT_LE(e.dirP95, 5.0);
  EXPECT_LE(e.k1p95, 0.02);
  EXPECT_LE(e.k2p95, 0.02);
}

// The point of the refinement: on irregular meshes the face-normal frame is
// tilted and Hamann's pure quadratic absorbs the tilt.
TEST(FeatureCurvature, NormalRefinementBeatsThePlainFit) {
  const TestSurface s = ellipsoidSurface(10, 7, 5, 30);
  const ErrorStats plain = measure(s, 2, NormalRefinement::kNone), graph = measure(s, 2, NormalRefinement::kGraph);
  EXPECT_LT(graph.hp95, 0.5 * plain.hp95);
  EXPECT_LT(graph.dirP95, plain.dirP95);
}

TEST(FeatureCurvature, EveryAnalyticSurfaceWithinTolerance) {
  struct Case {
    const char* name;
    TestSurface s;
    double k;  // p95 bound on k1, k2 errors (fraction of the curvature scale)
  };
  std::vector<Case> cases;
  cases.push_back({"cylinder", cylinderSurface(5, 20, 80, 50), 0.02});
  cases.push_back({"ellipsoid", ellipsoidSurface(10, 7, 5, 41), 0.03});
  cases.push_back({"saddle", heightFieldSurface([](double x, double y) { return (x * x - y * y) / 20; }, -5, 5, -5, 5, 60, 60), 0.02});
  for (auto& c : cases) {
    const ErrorStats e = measure(c.s, 2);
    EXPECT_LE(e.k1p95, c.k) << c.name;
    EXPECT_LE(e.k2p95, c.k) << c.name;
    EXPECT_LE(e.dirP95, 5.0) << c.name;
  }
}

TEST(FeatureCurvature, NoiseIsAveragedByLargerNeighbourhoods) {
  TestSurface s = sphereSurface(10, 41);
  addNormalNoise(s, 0.02 * meanEdgeLength(s.mesh), 11);
  const ErrorStats r1 = measure(s, 1), r3 = measure(s, 3);
  EXPECT_LT(r3.hp50, 0.5 * r1.hp50);
}

TEST(FeatureCurvature, RadiusNeighbourhoodMatchesRings) {
  const TestSurface s = sphereSurface(10, 41);
  const MeshAdjacency adj = buildMeshAdjacency(s.mesh);
  CurvatureOptions o;
  o.neighbourhood.radius = 2.5 * meanEdgeLength(s.mesh);
  auto pc = principalCurvatures(s.mesh, adj, o);
  ASSERT_TRUE(pc) << pc.message();
  const ErrorStats e = curvatureErrors(s, adj, *pc, 0);
  EXPECT_LE(e.hp95, 0.01);
  EXPECT_GE(*std::min_element(pc->neighbourCount.begin(), pc->neighbourCount.end()), 5);
}

TEST(FeatureCurvature, SignConventionFollowsTheTriangleOrientation) {
  TestSurface s = sphereSurface(5, 20);
  const MeshAdjacency adj = buildMeshAdjacency(s.mesh);
  auto outward = principalCurvatures(s.mesh, adj);
  ASSERT_TRUE(outward);
  for (auto& t : s.mesh.triangles) std::swap(t[1], t[2]);  // normals now point inward
  auto inward = principalCurvatures(s.mesh, adj);
  ASSERT_TRUE(inward);
  for (size_t v = 0; v < s.mesh.vertices.size(); v += 17) {
    EXPECT_NEAR(outward->k1[v], 0.2, 0.02);
    EXPECT_NEAR(outward->k2[v], 0.2, 0.02);
    EXPECT_NEAR(inward->k1[v], -0.2, 0.02);
    EXPECT_NEAR(inward->k2[v], -0.2, 0.02);
    const Eigen::Vector3d n(outward->normal[3 * v], outward->normal[3 * v + 1], outward->normal[3 * v + 2]);
    EXPECT_GT(n.dot(s.mesh.vertices[v].normalized()), 0.999);
  }
  const ShapeMetrics m = shapeMetrics(outward->k1, outward->k2);
  EXPECT_GT(m.shapeIndex[0], 0.95);  // a cap: protrusion, thesis Figure 40 "blue"
  const ShapeMetrics mi = shapeMetrics(inward->k1, inward->k2);
  EXPECT_LT(mi.shapeIndex[0], -0.95);
}

TEST(FeatureCurvature, ShapeMetricFormulas) {
  EXPECT_DOUBLE_EQ(shapeIndexOf(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(shapeIndexOf(-1, -1), -1.0);
  EXPECT_DOUBLE_EQ(shapeIndexOf(1, -1), 0.0);
  EXPECT_NEAR(shapeIndexOf(1, 0), 0.5, 1e-15);   // ridge
  EXPECT_NEAR(shapeIndexOf(0, -1), -0.5, 1e-15);  // rut
  EXPECT_DOUBLE_EQ(shapeIndexOf(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(curvednessOf(3, -4), std::sqrt(12.5));
  const ShapeMetrics m = shapeMetrics({0.5}, {-0.25});
  EXPECT_DOUBLE_EQ(m.mean[0], 0.125);
  EXPECT_DOUBLE_EQ(m.gauss[0], -0.125);
}

// Gauss-Bonnet: angle deficits of a closed genus-0 mesh sum to 4 pi, of a torus to 0;
// a vertex's deficit over its area approaches K.
TEST(FeatureCurvature, AngleDeficitObeysGaussBonnet) {
  const TestSurface sphere = sphereSurface(10, 20), torus = torusSurface(10, 3, 60, 24);
  const auto ds = angleDeficits(sphere.mesh, buildMeshAdjacency(sphere.mesh));
  const auto dt = angleDeficits(torus.mesh, buildMeshAdjacency(torus.mesh));
  double ss = 0, st = 0;
  for (double d : ds) ss += d;
  for (double d : dt) st += d;
  EXPECT_NEAR(ss, 4 * M_PI, 1e-9);
  EXPECT_NEAR(st, 0.0, 1e-9);
  // Planar interior vertex: 0; boundary vertex of a flat square corner: pi/2.
  TriangleMesh square;
  square.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0}};
  square.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  const auto dq = angleDeficits(square, buildMeshAdjacency(square));
  EXPECT_NEAR(dq[4], 0.0, 1e-12);
  EXPECT_NEAR(dq[0], M_PI / 2, 1e-12);
}

// Robustness: a tetrahedron (valence 3), a single triangle (boundary,
// 2 neighbours), degenerate (zero-area, repeated-position) triangles and an
// isolated vertex give finite values and say so in the flags.
TEST(FeatureCurvature, DegenerateInputsNeverGiveNaN) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1},  // tetrahedron
                {5, 0, 0}, {6, 0, 0}, {7, 0, 0},             // collinear: zero-area triangle
                {9, 9, 9},                                   // isolated
                {3, 3, 3}, {3, 3, 3}, {4, 3, 3}};            // coincident positions
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {4, 5, 6}, {8, 9, 10}};
  ASSERT_TRUE(validateTriangleMesh(m));
  const MeshAdjacency adj = buildMeshAdjacency(m);
  for (auto refine : {NormalRefinement::kNone, NormalRefinement::kGraph, NormalRefinement::kRefit})
    for (int rings = 1; rings <= 4; ++rings) {
      CurvatureOptions o;
      o.neighbourhood.rings = rings;
      o.normalRefinement = refine;
      auto pc = principalCurvatures(m, adj, o);
      ASSERT_TRUE(pc) << pc.message();
      for (size_t v = 0; v < m.vertices.size(); ++v) {
        EXPECT_TRUE(std::isfinite(pc->k1[v]) && std::isfinite(pc->k2[v])) << v;
        EXPECT_GE(pc->k1[v], pc->k2[v]);
        for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::isfinite(pc->direction1[3 * v + k])) << v;
        const Eigen::Vector3d d1(pc->direction1[3 * v], pc->direction1[3 * v + 1], pc->direction1[3 * v + 2]);
        EXPECT_NEAR(d1.norm(), 1.0, 1e-9) << v;
      }
      EXPECT_TRUE(pc->flags[7] & kCurvatureNoFit);
      EXPECT_EQ(pc->k1[7], 0.0);
      EXPECT_TRUE(pc->flags[4] & kCurvatureNormalFallback);
      EXPECT_TRUE(pc->flags[0] & kCurvatureGrownNeighbourhood);  // 3 neighbours < 5
    }
  auto features = surfaceFeatures(m);
  ASSERT_TRUE(features) << features.message();
  for (double e : features->extremality.eMax) EXPECT_TRUE(std::isfinite(e));
}

TEST(FeatureCurvature, BadOptionsAndMeshesAreErrors) {
  const TestSurface s = sphereSurface(5, 6);
  const MeshAdjacency adj = buildMeshAdjacency(s.mesh);
  CurvatureOptions o;
  o.neighbourhood.rings = 5;
  auto r = principalCurvatures(s.mesh, adj, o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.message().find("rings must be 1, 2, 3 or 4"), std::string::npos) << r.message();
  o.neighbourhood.rings = 2;
  o.neighbourhood.radius = -1;
  r = principalCurvatures(s.mesh, adj, o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.message().find("radius"), std::string::npos);
  TriangleMesh bad = s.mesh;
  bad.triangles[3][1] = 100000;
  auto f = surfaceFeatures(bad);
  ASSERT_FALSE(f);
  EXPECT_NE(f.message().find("triangle 3: vertex index 100000 out of range"), std::string::npos) << f.message();
  auto fromArrays = triangleMeshFromArrays({0, 0, 0, 1, 0, 0, 0, 1}, {0, 1, 2});
  ASSERT_FALSE(fromArrays);
  EXPECT_NE(fromArrays.message().find("not a multiple of 3"), std::string::npos);
}

}  // namespace
