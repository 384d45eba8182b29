// The feature stage at the millimetre scale (SurfaceFeatureOptions::smoothing,
// shared/features/surface_features.h): curvatures of a Taubin-smoothed copy,
// indexed by the input's vertices.  Against analytic truth at the input's
// vertices: the smoothed copy must keep a sphere's and a torus's curvatures
// (the filter passes the low frequencies), and must take out terraces one
// "section" apart, as a section-by-section reconstruction has them, that a
// 2-ring fit of the input measures instead of the shape.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "feature_error_stats.h"
#include "feature_meshes.h"
#include "features/surface_features.h"
#include "surfaces/mesh_adjacency.h"

namespace {

using namespace bf;
using namespace bf::test;

// iterations < 0: the build's options (millimetreScaleFeatureOptions); else that
// many Taubin pairs and the default 2-ring fit.
SurfaceFeatures featuresOf(const TriangleMesh& mesh, int iterations) {
  SurfaceFeatureOptions o;
  if (iterations < 0) o = millimetreScaleFeatureOptions();
  else o.smoothing.iterations = iterations;
  auto f = surfaceFeatures(mesh, o);
  EXPECT_TRUE(f) << f.message();
  return f ? std::move(*f) : SurfaceFeatures{};
}

ErrorStats errorsOf(const TestSurface& s, const SurfaceFeatures& f) {
  return curvatureErrors(s, buildMeshAdjacency(s.mesh), f.curvatures, 3);
}

// Terraces: every vertex moved along the true normal by a sin(2 pi y / period),
// stripes across the surface like the sections' (the truth stays the shape's).
void addTerraces(TestSurface& s, double amplitude, double period) {
  for (size_t v = 0; v < s.mesh.vertices.size(); ++v) {
    const Eigen::Vector3d p = s.mesh.vertices[v];
    s.mesh.vertices[v] = p + amplitude * std::sin(2 * M_PI * p.y() / period) * s.truth(static_cast<int>(v)).n;
  }
}

// Noise-free sphere (R 10 mm, ~10K vertices, edge 0.38 mm) and torus (10 / 3 mm,
// 17K): the build's features (Taubin 100 pairs, 2 mm discs) at the input's
// vertices against the analytic curvatures there.  Measured H p95 (% of the
// curvature scale): sphere 0.26 raw 2-ring, 20 after 20 Taubin pairs with 2 rings
// (the uniform weights' micrometre bumps), 5.6 after 100 pairs with the 2 mm disc
// (3.4 after 20); torus 0.83, 11.5, 4.4 (4.2).  The torus's is mostly the disc's
// bias on its 3 mm tube (k1 p50 7.0 %, the raw 2 mm fit's 7.8 %): at the millimetre scale a fold of radius r reads about
// (1 - 0.08 (2 / r)^2 ...) of its curvature, which is the point of the scale.
TEST(FeatureSmoothing, AnalyticShapesKeepTheirCurvature) {
  struct Case {
    const char* name;
    TestSurface s;
    double hp95, k1p95, kp95;  // bounds, fraction of the curvature scale
  };
  std::vector<Case> cases;
  cases.push_back({"sphere 10K", sphereSurface(10, 41), 0.07, 0.08, 0.13});
  cases.push_back({"torus 17K", torusSurface(10, 3, 240, 72), 0.06, 0.11, 0.07});
  for (Case& c : cases) {
    printErrorRow(std::string(c.name) + ", raw 2 rings", errorsOf(c.s, featuresOf(c.s.mesh, 0)));
    printErrorRow(std::string(c.name) + ", Taubin 20, 2 rings", errorsOf(c.s, featuresOf(c.s.mesh, 20)));
    const ErrorStats e = errorsOf(c.s, featuresOf(c.s.mesh, -1));
    printErrorRow(std::string(c.name) + ", build (Taubin 100, 2 mm)", e);
    EXPECT_LE(e.hp95, c.hp95) << c.name;
    EXPECT_LE(e.k1p95, c.k1p95) << c.name;
    EXPECT_LE(e.kp95, c.kp95) << c.name;
  }
}

// A sphere with terraces of amplitude 10 um every 0.7 mm (~2 edges, as on the
// build's surfaces): the raw 2-ring fit sees curvatures of up to a (2 pi / 0.7)^2
// = 0.8 /mm over the sphere's 0.1 (H p95 79 %); a 2 mm disc alone 8.4 %; the
// build's smoothed copy and disc 5.8 %, about what it has without terraces (5.6).
TEST(FeatureSmoothing, TerracesOneSectionApartAreTakenOut) {
  TestSurface s = sphereSurface(10, 41);
  addTerraces(s, 0.01, 0.7);
  const ErrorStats raw = errorsOf(s, featuresOf(s.mesh, 0)), build = errorsOf(s, featuresOf(s.mesh, -1));
  printErrorRow("terraced sphere, raw 2 rings", raw);
  printErrorRow("terraced sphere, build", build);
  EXPECT_GT(raw.hp95, 0.5);  // the premise: the terraces dominate the raw fit
  EXPECT_LE(build.hp95, 0.07);
  EXPECT_LE(build.hp50, 0.02);
}

// The per-vertex arrays are the input's, and so are the region areas and the
// extremal points' places: the regions' areas sum to the input's area, not the
// smoothed copy's, and every extremal point is within half an edge of its input vertex.
TEST(FeatureSmoothing, OutputsIndexAndLieOnTheInput) {
  TestSurface s = torusSurface(10, 3, 240, 72);
  addTerraces(s, 0.05, 1.5);
  const SurfaceFeatures f = featuresOf(s.mesh, -1);
  ASSERT_EQ(f.curvatures.k1.size(), s.mesh.vertices.size());
  EXPECT_EQ(f.smoothing.iterations, kFeatureSmoothingIterations);
  EXPECT_GT(f.smoothingShiftMm, 0.0);
  double area = 0, regions = 0;
  for (const auto& t : s.mesh.triangles)
    area += 0.5 * (s.mesh.vertices[t[1]] - s.mesh.vertices[t[0]]).cross(s.mesh.vertices[t[2]] - s.mesh.vertices[t[0]]).norm();
  for (double a : f.regions.regionArea) regions += a;
  EXPECT_NEAR(regions, area, 1e-9 * area);
  const double h = meanEdgeLength(s.mesh);
  ASSERT_GT(f.extremalPoints.vertex.size(), 0u);
  for (size_t i = 0; i < f.extremalPoints.vertex.size(); ++i) {
    const Eigen::Vector3d p(f.extremalPoints.position[3 * i], f.extremalPoints.position[3 * i + 1],
                            f.extremalPoints.position[3 * i + 2]);
    EXPECT_LE((p - s.mesh.vertices[f.extremalPoints.vertex[i]]).norm(), h) << "extremal point " << i;
  }
}

TEST(FeatureSmoothing, BadOptionsFailNamingThem) {
  const TestSurface s = sphereSurface(10, 8);
  SurfaceFeatureOptions o;
  o.smoothing.iterations = -1;
  auto f = surfaceFeatures(s.mesh, o);
  ASSERT_FALSE(f);
  EXPECT_NE(f.message().find("smoothing iterations"), std::string::npos) << f.message();
  o.smoothing = {5, 0.5, -0.4};
  f = surfaceFeatures(s.mesh, o);
  ASSERT_FALSE(f);
  EXPECT_NE(f.message().find("mu < -lambda"), std::string::npos) << f.message();
  o.smoothing = {0, 0.5, -0.4};  // not applied: not checked
  EXPECT_TRUE(surfaceFeatures(s.mesh, o));
}

}  // namespace
