// meshSelfIntersects (native/reconstruct/self_intersection.h) against its
// peer, CGAL Polygon_mesh_processing::does_self_intersect on a Surface_mesh
// of the same triangles: hand-made cases of each kind of contact, jittered
// spheres, coarse enough that some jitters fold the surface, and boxes of
// coplanar faces jittered within their planes (the reconstructions' walls and
// mid-height faces, where the projection shortcut decides most pairs).
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <map>
#include <random>

#include <Eigen/Geometry>

#include "column_meshes.h"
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

// The faces in some intersecting pair by PMP::self_intersections, sorted.
std::vector<int> peerIntersectingFaces(const TriangleMesh& mesh) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  Mesh sm;
  std::vector<Mesh::Vertex_index> v;
  for (const auto& p : mesh.vertices) v.push_back(sm.add_vertex(K::Point_3(p.x(), p.y(), p.z())));
  for (const auto& t : mesh.triangles) sm.add_face(v[t[0]], v[t[1]], v[t[2]]);
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections(sm, std::back_inserter(pairs));
  std::vector<int> faces;
  for (const auto& [a, b] : pairs) faces.push_back(static_cast<int>(a)), faces.push_back(static_cast<int>(b));
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  return faces;
}

// An octahedron split `levels` times, on the unit sphere (column_meshes.h).
TriangleMesh sphere(int levels) { return test::octaSphere(levels); }

bool ours(const TriangleMesh& m) {
  auto r = meshSelfIntersects(m);
  EXPECT_TRUE(r.isOk());
  return r.isOk() && *r == SelfIntersection::found;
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

TEST(SelfIntersection, CoplanarFoldAcrossASharedEdge) {
  // Vertex 2 moved into the plane of (3, 0, 4) (x - y + z = 1, exactly) and
  // inside it: (0, 2, 4) lies flat on (3, 0, 4), across their shared edge 0-4.
  TriangleMesh m = sphere(0);
  m.vertices[2] = {0.5, -0.25, 0.25};
  EXPECT_TRUE(peerSelfIntersects(m));
  EXPECT_TRUE(ours(m));
  // The same point on the far side of the edge, in the same plane: flat, not folded.
  m.vertices[2] = {0.75, 0.25, 0.5};
  EXPECT_EQ(ours(m), peerSelfIntersects(m));
}

TEST(SelfIntersection, CoplanarPairAcrossTheirEdge) {
  // Two triangles sharing edge 0-1 in the plane z = 0.5: d on c's side of
  // the edge (folded flat onto it) or on the far side (a flat strip).
  for (double dy : {0.5, -1.0}) {
    TriangleMesh m;
    m.vertices = {{0, 0, 0.5}, {1, 0, 0.5}, {0.5, 1, 0.5}, {0.25, dy, 0.5}};
    m.triangles = {{0, 1, 2}, {1, 0, 3}};
    const bool peer = peerSelfIntersects(m);
    EXPECT_EQ(peer, dy > 0);
    EXPECT_EQ(ours(m), peer) << "dy " << dy;
  }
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

// The listing variant: with every triangle flagged, the same faces as PMP's self_intersections; with only the
// triangles of some vertices flagged, exactly the listed faces in a pair with one of them.
TEST(SelfIntersection, ListsTheFacesPmpLists) {
  std::mt19937 rng(5);
  int listed = 0;
  for (int trial = 0; trial < 40; ++trial) {
    TriangleMesh m = sphere(2 + trial % 2);
    std::normal_distribution<double> noise(0.0, 0.02 + 0.003 * trial);
    for (auto& p : m.vertices) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const std::vector<int> peer = peerIntersectingFaces(m);
    auto all = selfIntersectingTriangles(m, std::vector<uint8_t>(m.triangles.size(), 1));
    ASSERT_TRUE(all.isOk());
    EXPECT_EQ(*all, peer) << "trial " << trial;
    listed += !peer.empty();
    // Flag the upper half: every listed face must be in a pair with a flagged face, and every peer face of
    // such a pair must be listed (checked through the flagged ones themselves).
    std::vector<uint8_t> upper(m.triangles.size(), 0);
    for (size_t t = 0; t < m.triangles.size(); ++t) upper[t] = m.vertices[m.triangles[t][0]].z() > 0;
    auto some = selfIntersectingTriangles(m, upper);
    ASSERT_TRUE(some.isOk());
    for (int t : *some) EXPECT_TRUE(std::binary_search(peer.begin(), peer.end(), t)) << "trial " << trial;
    for (int t : peer)
      if (upper[t]) EXPECT_TRUE(std::binary_search(some->begin(), some->end(), t)) << "trial " << trial;
  }
  EXPECT_GT(listed, 5);
  EXPECT_LT(listed, 40);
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

// A box [0,1]^3 with each face an n x n grid of squares split into two
// triangles, outward; vertices on its faces' interiors listed in `inner`
// with the axis they may not move along (the face's normal).
TriangleMesh gridBox(int n, std::vector<std::pair<int, int>>& inner) {
  TriangleMesh m;
  std::map<std::array<int, 3>, int> id;  // lattice point (units of 1/n) -> vertex
  auto vertex = [&](std::array<int, 3> q) {
    auto [it, fresh] = id.emplace(q, static_cast<int>(m.vertices.size()));
    if (fresh) m.vertices.emplace_back(q[0] / double(n), q[1] / double(n), q[2] / double(n));
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          int c[4];
          const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
          for (int k = 0; k < 4; ++k) {
            std::array<int, 3> q{};
            q[axis] = side * n;
            q[u] = i + di[k];
            q[v] = j + dj[k];
            c[k] = vertex(q);
            if (i + di[k] > 0 && i + di[k] < n && j + dj[k] > 0 && j + dj[k] < n)
              inner.emplace_back(c[k], axis);
          }
          // (u, v, axis) is right-handed: ccw in (u, v) faces +axis.
          if (side == 1) {
            m.triangles.push_back({c[0], c[1], c[2]});
            m.triangles.push_back({c[0], c[2], c[3]});
          } else {
            m.triangles.push_back({c[0], c[2], c[1]});
            m.triangles.push_back({c[0], c[3], c[2]});
          }
        }
    }
  std::sort(inner.begin(), inner.end());
  inner.erase(std::unique(inner.begin(), inner.end()), inner.end());
  return m;
}

TEST(SelfIntersection, AgreesWithPmpOnCoplanarFacesJitteredInTheirPlanes) {
  std::mt19937 rng(5);
  int intersecting = 0, trials = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<std::pair<int, int>> inner;
    TriangleMesh m = gridBox(6, inner);
    // Within the face's plane only, so neighbours stay exactly coplanar;
    // large enough now and then to fold a fan over its neighbours.
    std::normal_distribution<double> noise(0.0, 0.01 + 0.002 * trial);
    for (const auto& [v, axis] : inner)
      for (int d = 0; d < 3; ++d)
        if (d != axis) m.vertices[v][d] += noise(rng);
    if (trial % 3 == 2) {  // rotated: coplanar only up to rounding
      const Eigen::Matrix3d r =
          (Eigen::AngleAxisd(0.3 + trial, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
      for (auto& p : m.vertices) p = r * p;
    }
    const bool peer = peerSelfIntersects(m);
    intersecting += peer;
    ++trials;
    EXPECT_EQ(ours(m), peer) << "trial " << trial;
  }
  EXPECT_GT(intersecting, 5);
  EXPECT_LT(intersecting, trials - 5);
}

TEST(SelfIntersection, AgreesWithPmpOnCoplanarBoxesOverlapping) {
  // Two grid boxes whose faces lie in the same planes: apart, touching
  // across a face plane, and overlapping in it.
  for (double shift : {1.5, 1.0, 0.75, 0.5}) {
    std::vector<std::pair<int, int>> inner;
    TriangleMesh m = gridBox(4, inner), other = gridBox(4, inner);
    const int n = static_cast<int>(m.vertices.size());
    for (auto p : other.vertices) m.vertices.push_back(p + Eigen::Vector3d(shift, 0.25, 0));
    for (auto t : other.triangles) m.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
    const bool peer = peerSelfIntersects(m);
    EXPECT_EQ(peer, shift <= 1.0) << "shift " << shift;  // the fixture has both kinds
    EXPECT_EQ(ours(m), peer) << "shift " << shift;
  }
}

}  // namespace
}  // namespace bf
