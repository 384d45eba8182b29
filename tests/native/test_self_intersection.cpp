// meshSelfIntersects (native/reconstruct/self_intersection.h) against its
// peer, CGAL Polygon_mesh_processing::does_self_intersect on a Surface_mesh
// of the same triangles: hand-made cases of each kind of contact, and
// jittered spheres, coarse enough that some jitters fold the surface.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <map>
#include <random>

#include "reconstruct/self_intersection.h"

namespace bf {
namespace {

bool peerSelfIntersects(const TriangleMesh& mesh) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  CGAL::Surface_mesh<K::Point_3> sm;
  std::vector<CGAL::Surface_mesh<K::Point_3>::Vertex_index> v;
  for (const auto& p : mesh.vertices) v.push_back(sm.add_vertex(K::Point_3(p.x(), p.y(), p.z())));
  for (const auto& t : mesh.triangles) EXPECT_NE(sm.add_face(v[t[0]], v[t[1]], v[t[2]]), sm.null_face());
  return CGAL::Polygon_mesh_processing::does_self_intersect(sm);
}

// An octahedron split `levels` times (each triangle into four), on the unit sphere.
TriangleMesh sphere(int levels) {
  TriangleMesh m;
  m.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back((0.5 * (m.vertices[a] + m.vertices[b])).normalized());
      return mid[key] = static_cast<int>(m.vertices.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& t : m.triangles) {
      const int a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), c = midpoint(t[2], t[0]);
      next.push_back({t[0], a, c});
      next.push_back({a, t[1], b});
      next.push_back({c, b, t[2]});
      next.push_back({a, b, c});
    }
    m.triangles = std::move(next);
  }
  return m;
}

bool ours(const TriangleMesh& m) {
  auto r = meshSelfIntersects(m);
  EXPECT_TRUE(r.isOk());
  return r.isOk() && *r;
}

TEST(SelfIntersection, ClosedSphereIsFree) {
  const TriangleMesh m = sphere(3);
  EXPECT_FALSE(peerSelfIntersects(m));
  EXPECT_FALSE(ours(m));
}

TEST(SelfIntersection, VertexPushedThroughTheOppositeSide) {
  TriangleMesh m = sphere(1);
  m.vertices[4] = {0, 0, -1.5};  // the top vertex below the bottom one: its fan crosses the lower half
  EXPECT_TRUE(peerSelfIntersects(m));
  EXPECT_TRUE(ours(m));
}

TEST(SelfIntersection, FoldAcrossASharedEdge) {
  // Two triangles of an octahedron made coplanar and overlapping across their edge.
  TriangleMesh m = sphere(0);
  m.vertices[2] = {0.5, -0.5, 0.5};  // (0, 2, 4) folds onto (3, 0, 4)'s side of edge 0-4
  EXPECT_EQ(ours(m), peerSelfIntersects(m));
}

TEST(SelfIntersection, DegenerateTriangleCounts) {
  TriangleMesh m = sphere(1);
  // Move a vertex onto the segment between two of its neighbours' positions.
  const auto& t = m.triangles[0];
  m.vertices[t[0]] = 0.5 * (m.vertices[t[1]] + m.vertices[t[2]]);
  EXPECT_TRUE(peerSelfIntersects(m));
  EXPECT_TRUE(ours(m));
}

TEST(SelfIntersection, AgreesWithPmpOnJitteredSpheres) {
  std::mt19937 rng(7);
  int intersecting = 0;
  for (int trial = 0; trial < 150; ++trial) {
    TriangleMesh m = sphere(2 + trial % 2);
    std::normal_distribution<double> noise(0.0, 0.02 + 0.001 * trial);
    for (auto& p : m.vertices) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const bool peer = peerSelfIntersects(m);
    intersecting += peer;
    EXPECT_EQ(ours(m), peer) << "trial " << trial;
  }
  // Both kinds occur, so the agreement means something.
  EXPECT_GT(intersecting, 10);
  EXPECT_LT(intersecting, 140);
}

TEST(SelfIntersection, AgreesWithPmpWhenSplitIntoParts) {
  // Enough triangles for several parts of the sweep (32K each).
  std::mt19937 rng(11);
  for (int trial = 0; trial < 3; ++trial) {
    TriangleMesh m = sphere(6);  // 32768 triangles
    TriangleMesh two = m;
    for (auto& p : m.vertices) two.vertices.push_back(p * 0.999 + Eigen::Vector3d(0, 0, trial == 0 ? 0 : 0.01));
    for (const auto& t : m.triangles) {
      const int n = static_cast<int>(m.vertices.size());
      two.triangles.push_back({t[0] + n, t[2] + n, t[1] + n});  // an inner shell, inward
    }
    std::normal_distribution<double> noise(0.0, 0.0005);
    if (trial == 2)
      for (auto& p : two.vertices) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    EXPECT_EQ(ours(two), peerSelfIntersects(two)) << "trial " << trial;
  }
}

}  // namespace
}  // namespace bf
