// The gyral labelling of one surface (shared/anatomy/gyral_labelling.h) on a
// folded sphere whose fundi are analytic circles: r(θ) = R + A cos(2π R θ / L)
// with π R / L an integer, so both poles are crests and the surface is smooth.
// The atlas's borders are 2 mm off the fundi and a medial wedge is unlabelled;
// the borders must come back onto the fundi, every gyrus a disk, the wedge
// left out.  On the unfolded sphere (A = 0) there is no fundus: the borders
// must be the atlas's.
#include <gtest/gtest.h>

#include <cmath>

#include "anatomy/convex_hull.h"
#include "anatomy/gyral_labelling.h"
#include "anatomy/gyral_watershed.h"
#include "anatomy/sulcal_depth.h"
#include "feature_meshes.h"

namespace bf {
namespace {

constexpr double kR = 40, kPeriods = 5;
const double kL = M_PI * kR / kPeriods;

struct FoldedSphere {
  double amplitude;
  double radius(double theta) const { return kR + amplitude * std::cos(2 * M_PI * kR * theta / kL); }
  // Fundus k (0..4) at arc s = L/2 + k L from the north pole: the circle (rho, z).
  Eigen::Vector2d fundus(int k) const {
    const double theta = (0.5 * kL + k * kL) / kR;
    return radius(theta) * Eigen::Vector2d(std::sin(theta), std::cos(theta));
  }
  static double thetaOf(const Eigen::Vector3d& p) { return std::acos(std::clamp(p.z() / p.norm(), -1.0, 1.0)); }
  static bool inWedge(const Eigen::Vector3d& p) {
    return std::abs(std::atan2(p.y(), -p.x())) < 30.0 * M_PI / 180.0;  // azimuth within 30 degrees of -x
  }
  // The atlas's gyrus (1..6), its borders at the fundi + shift mm of arc; 0 in the wedge.
  static int atlasLabel(const Eigen::Vector3d& p, double shiftMm) {
    if (inWedge(p)) return 0;
    const double s = kR * thetaOf(p);
    int k = 1;
    for (int f = 0; f < kPeriods; ++f)
      if (s > 0.5 * kL + f * kL + shiftMm) ++k;
    return k;
  }
  double distanceToFundus(const Eigen::Vector3d& p) const {
    const Eigen::Vector2d q(std::hypot(p.x(), p.y()), p.z());
    double best = 1e300;
    for (int k = 0; k < kPeriods; ++k) best = std::min(best, (q - fundus(k)).norm());
    return best;
  }
  test::TestSurface mesh(int n) const {
    const FoldedSphere self = *this;
    return test::cubeSphereSurface(
        n, 0.3, 7,
        [self](const Eigen::Vector3d& u) { return Eigen::Vector3d(self.radius(thetaOf(u)) * u); },
        [self](const Eigen::Vector3d& p) { return p.norm() - self.radius(thetaOf(p)); });
  }
};

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

struct Labelled {
  TriangleMesh mesh;
  std::vector<int> atlas;
  GyralLabelling result;
};

Labelled labelFolded(double amplitude, double shiftMm) {
  const FoldedSphere sphere{amplitude};
  Labelled l;
  l.mesh = sphere.mesh(100).mesh;
  const MeshAdjacency adjacency = buildMeshAdjacency(l.mesh);
  auto hull = convexHullPlanes(l.mesh.vertices);
  EXPECT_TRUE(hull.isOk()) << hull.message();
  const std::vector<double> depth = depthBelowHull(l.mesh.vertices, *hull);
  for (const auto& p : l.mesh.vertices) l.atlas.push_back(FoldedSphere::atlasLabel(p, shiftMm));
  l.result = labelGyri(l.mesh, adjacency, l.mesh.vertices, depth, vertexAreas(l.mesh, l.mesh.vertices), l.atlas);
  return l;
}

// Two fronts meeting on a fundus whose vertices lie exactly on it (a V valley along x = 0 on a regular grid, every
// fundus vertex offered by both fronts at the same height): the border must lie on the fundus whichever side has
// the smaller label, not half an edge into one gyrus (the tie once went to the smaller label, every time).
TEST(GyralWatershed, ContestedFundusIsNotGivenToTheSmallerLabel) {
  const test::TestSurface s = test::heightFieldSurface([](double x, double) { return -std::abs(x); }, -5, 5, 0, 10, 40, 40, 0.0);
  const TriangleMesh& m = s.mesh;
  const MeshAdjacency adjacency = buildMeshAdjacency(m);
  std::vector<double> depth;
  int onFundus = 0;
  for (const auto& p : m.vertices) {
    depth.push_back(5 - std::abs(p.x()));
    onFundus += std::abs(p.x()) < 1e-9;
  }
  ASSERT_GT(onFundus, 20);
  const double edge = 10.0 / 40;
  for (const auto [left, right] : {std::pair{1, 2}, std::pair{2, 1}}) {
    std::vector<int> seeds;
    for (const auto& p : m.vertices) seeds.push_back(p.x() < -3 ? left : p.x() > 3 ? right : 0);
    const std::vector<int> labels = seededWatershed(adjacency, depth, seeds);
    double sum = 0;
    int count = 0;
    for (size_t v = 0; v < m.vertices.size(); ++v)
      for (const int* u = adjacency.neighboursBegin(static_cast<int>(v)); u != adjacency.neighboursEnd(static_cast<int>(v)); ++u)
        if (labels[v] > 0 && labels[*u] > 0 && labels[v] != labels[*u]) sum += 0.5 * (m.vertices[v].x() + m.vertices[*u].x()), ++count;
    ASSERT_GT(count, 0);
    EXPECT_LT(std::abs(sum / count), 0.25 * edge) << "left label " << left << ": mean border x " << sum / count;
  }
}

TEST(GyralLabelling, BordersMoveFromTheAtlasOntoTheFundi) {
  const FoldedSphere sphere{3.0};
  const Labelled l = labelFolded(sphere.amplitude, 2.0);
  const GyralLabelling& r = l.result;
  // Six gyri (two caps, four bands), five borders, each on its fundus.
  ASSERT_EQ(r.borders.size(), 5u);
  std::vector<double> atlasDistance, ourDistance;
  for (size_t i = 0; i < r.borders.size(); ++i) {
    EXPECT_EQ(r.borders[i].b, r.borders[i].a + 1);
    EXPECT_TRUE(r.verdicts[i].onFundus) << "border " << r.borders[i].a << "-" << r.borders[i].b << " fraction "
                                        << r.verdicts[i].fraction;
    for (const auto& p : r.borders[i].line) ourDistance.push_back(sphere.distanceToFundus(p));
  }
  // The atlas's own borders are 2 mm of arc off (about 2 mm in space): the test can fail.
  const std::vector<LabelBorder> atlasBorders = labelBorders(l.mesh, l.mesh.vertices, l.atlas);
  for (const auto& b : atlasBorders)
    for (const auto& p : b.line) atlasDistance.push_back(sphere.distanceToFundus(p));
  EXPECT_GT(percentile(atlasDistance, 0.5), 1.5);
  EXPECT_LE(percentile(ourDistance, 0.95), 1.0) << "median " << percentile(ourDistance, 0.5);
  EXPECT_TRUE(r.cleaning.disks);
  // The wedge stays out, the rest stays in.
  int wedge = 0, wedgeOut = 0, rest = 0, restIn = 0;
  for (size_t v = 0; v < l.mesh.vertices.size(); ++v) {
    if (FoldedSphere::inWedge(l.mesh.vertices[v])) ++wedge, wedgeOut += r.labels[v] == 0;
    else ++rest, restIn += r.labels[v] > 0;
  }
  EXPECT_GE(wedgeOut, 0.99 * wedge);
  EXPECT_GE(restIn, 0.99 * rest);
}

TEST(GyralLabelling, WithoutAFoldTheAtlasBorderIsKept) {
  const Labelled l = labelFolded(0.0, 2.0);
  const GyralLabelling& r = l.result;
  ASSERT_EQ(r.borders.size(), 5u);
  const FoldedSphere sphere{0.0};
  std::vector<double> offAtlas;
  for (size_t i = 0; i < r.borders.size(); ++i) {
    EXPECT_FALSE(r.verdicts[i].onFundus);
    EXPECT_TRUE(r.atlasBorderKept[i]);
    // Distance of the border from the atlas's border circle (fundus + 2 mm of arc).
    const int k = r.borders[i].a - 1;
    const double theta = (0.5 * kL + k * kL + 2.0) / kR;
    const Eigen::Vector2d c = kR * Eigen::Vector2d(std::sin(theta), std::cos(theta));
    for (const auto& p : r.borders[i].line) offAtlas.push_back((Eigen::Vector2d(std::hypot(p.x(), p.y()), p.z()) - c).norm());
  }
  EXPECT_LE(percentile(offAtlas, 0.95), 1.0);
  EXPECT_TRUE(r.cleaning.disks);
}

TEST(GyralLabelling, FragmentsAndHolesBecomeDisks) {
  // A band's label with an island of another label inside it.
  const FoldedSphere sphere{3.0};
  TriangleMesh mesh = sphere.mesh(60).mesh;
  const MeshAdjacency adjacency = buildMeshAdjacency(mesh);
  std::vector<int> labels(mesh.vertices.size());
  for (size_t v = 0; v < labels.size(); ++v) labels[v] = FoldedSphere::atlasLabel(mesh.vertices[v], 0) > 3 ? 2 : 1;
  const Eigen::Vector3d hole = mesh.vertices[0];  // somewhere: a disk of label 3 inside whichever region
  std::vector<double> area = vertexAreas(mesh, mesh.vertices);
  int island = 0;
  for (size_t v = 0; v < labels.size(); ++v)
    if ((mesh.vertices[v] - hole).norm() < 4) labels[v] = 3, ++island;
  ASSERT_GT(island, 10);
  EXPECT_FALSE(gyriAreDisks(mesh, adjacency, labels));  // label 3 is a disk, but the region around it has a hole
  const DiskCleaning c = makeGyriDisks(mesh, adjacency, area, labels, 50);
  EXPECT_TRUE(c.disks);
  EXPECT_TRUE(gyriAreDisks(mesh, adjacency, labels));
  EXPECT_GE(c.holesFilled, 1);
  // The island is a whole gyrus: kept (not filled away), and the region around it cut open to the other region
  // along a path of its vertices given to the island.
  EXPECT_TRUE(c.swallowed.empty());
  int kept = 0;
  bool reachesOut = false;
  const int around = FoldedSphere::atlasLabel(hole, 0) > 3 ? 2 : 1, other = 3 - around;
  for (size_t v = 0; v < labels.size(); ++v) {
    if (labels[v] != 3) continue;
    ++kept;
    for (const int* u = adjacency.neighboursBegin(static_cast<int>(v)); u != adjacency.neighboursEnd(static_cast<int>(v)); ++u)
      reachesOut |= labels[*u] == other;
  }
  EXPECT_GE(kept, island);
  EXPECT_TRUE(reachesOut);
}

}  // namespace
}  // namespace bf
