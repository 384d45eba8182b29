// TriangleBvh (shared/surfaces/triangle_bvh.h) against CGAL: closest points
// against AABB_tree::closest_point_and_primitive, first segment hits against
// the intersections of every primitive AABB_tree reports, inside against
// Side_of_triangle_mesh; on a sphere, a jittered sphere and a folded bumpy
// sphere.  Plus brute force for maxDistance and skip lists, every hit of a
// segment, a refitted tree after the vertices moved, and the pseudo-normal
// side (shared/surfaces/pseudo_normal_side.h) against Side_of_triangle_mesh.
#include <gtest/gtest.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <cstdio>
#include <random>

#include "column_meshes.h"
#include "surfaces/mesh_adjacency.h"
#include "surfaces/pseudo_normal_side.h"
#include "surfaces/triangle_bvh.h"

namespace bf {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalTriangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, CgalTriangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

K::Point_3 P(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

struct Peer {
  CgalTriangles triangles;
  Tree tree;
  CGAL::Surface_mesh<K::Point_3> sm;
  explicit Peer(const TriangleMesh& m) {
    for (const auto& t : m.triangles)
      triangles.emplace_back(P(m.vertices[t[0]]), P(m.vertices[t[1]]), P(m.vertices[t[2]]));
    tree.insert(triangles.cbegin(), triangles.cend());
    tree.build();
    tree.accelerate_distance_queries();
    std::vector<CGAL::Surface_mesh<K::Point_3>::Vertex_index> v;
    for (const auto& p : m.vertices) v.push_back(sm.add_vertex(P(p)));
    for (const auto& t : m.triangles) sm.add_face(v[t[0]], v[t[1]], v[t[2]]);
  }
  // Sorted parameters t of the segment's crossings with the triangles, with the triangle ids.
  std::vector<std::pair<double, int>> crossings(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    std::vector<Primitive::Id> hit;
    const K::Segment_3 s(P(a), P(b));
    tree.all_intersected_primitives(s, std::back_inserter(hit));
    std::vector<std::pair<double, int>> out;
    const double len = (b - a).norm();
    for (const auto& id : hit) {
      const auto x = CGAL::intersection(s, *id);
      if (!x) continue;
      if (const K::Point_3* p = boost::get<K::Point_3>(&*x)) {
        const double t = std::sqrt(CGAL::to_double(CGAL::squared_distance(*p, s.source()))) / len;
        out.push_back({t, static_cast<int>(id - triangles.cbegin())});
      }
    }
    std::sort(out.begin(), out.end());
    return out;
  }
};

struct Case {
  const char* name;
  TriangleMesh mesh;
};

std::vector<Case> cases() {
  test::BumpySphere bumpy;
  return {{"sphere", test::octaSphere(5, 10)},
          {"jittered sphere", test::jittered(test::octaSphere(5, 10), 0.08, 7)},
          {"bumpy sphere", bumpy.mesh(5)}};
}

Eigen::Vector3d randomPoint(std::mt19937& rng, double extent) {
  std::uniform_real_distribution<double> u(-extent, extent);
  return {u(rng), u(rng), u(rng)};
}

TEST(TriangleBvh, ClosestPointMatchesCgalAabbTree) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.name);
    const TriangleBvh bvh(c.mesh);
    const Peer peer(c.mesh);
    std::mt19937 rng(1);
    double worst = 0;
    for (int q = 0; q < 3000; ++q) {
      // Half far, half within a millimetre of a vertex (where the nearest triangle changes often).
      Eigen::Vector3d p = randomPoint(rng, 30);
      if (q % 2) p = c.mesh.vertices[rng() % c.mesh.vertices.size()] + randomPoint(rng, 1);
      const ClosestPoint ours = bvh.closestPoint(p);
      ASSERT_GE(ours.triangle, 0);
      const auto [cp, id] = peer.tree.closest_point_and_primitive(P(p));
      const double theirs = std::sqrt(CGAL::to_double(CGAL::squared_distance(cp, P(p))));
      worst = std::max(worst, std::abs(ours.distance - theirs));
      EXPECT_NEAR(ours.distance, (ours.point - p).norm(), 1e-12);
      const auto& t = c.mesh.triangles[ours.triangle];
      const Eigen::Vector3d fromBary = ours.barycentric[0] * c.mesh.vertices[t[0]] +
                                       ours.barycentric[1] * c.mesh.vertices[t[1]] +
                                       ours.barycentric[2] * c.mesh.vertices[t[2]];
      EXPECT_LT((fromBary - ours.point).norm(), 1e-9);
      EXPECT_GE(ours.barycentric.minCoeff(), -1e-12);
    }
    EXPECT_LT(worst, 1e-10);
  }
}

TEST(TriangleBvh, ClosestPointHonoursMaxDistance) {
  const TriangleMesh m = test::octaSphere(4, 10);
  const TriangleBvh bvh(m);
  EXPECT_EQ(bvh.closestPoint({0, 0, 0}, 9.5).triangle, -1);  // the sphere's inscribed radius exceeds 9.5
  const ClosestPoint c = bvh.closestPoint({0, 0, 0}, 10.5);
  EXPECT_GE(c.triangle, 0);
  EXPECT_NEAR(c.distance, 10, 0.1);
}

TEST(TriangleBvh, FirstHitMatchesCgalIntersections) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.name);
    const TriangleBvh bvh(c.mesh);
    const Peer peer(c.mesh);
    std::mt19937 rng(2);
    int hits = 0, skipped = 0;
    for (int q = 0; q < 3000; ++q) {
      Eigen::Vector3d a = randomPoint(rng, 25), b = randomPoint(rng, 25);
      if (q % 3 == 0) b = a + randomPoint(rng, 2);  // short segments, mostly no hit
      const auto truth = peer.crossings(a, b);
      const SegmentHit ours = bvh.firstHit(a, b);
      ASSERT_EQ(ours.triangle >= 0, !truth.empty()) << q;
      if (truth.empty()) continue;
      ++hits;
      EXPECT_NEAR(ours.t, truth[0].first, 1e-9);
      // Skipping the first crossing (and a triangle sharing its point, if the segment passed an edge) gives the next.
      std::vector<int> skip;
      for (const auto& [t, id] : truth)
        if (t <= truth[0].first + 1e-12) skip.push_back(id);
      const SegmentHit next = bvh.firstHit(a, b, skip);
      if (truth.size() > skip.size()) {
        ++skipped;
        EXPECT_NEAR(next.t, truth[skip.size()].first, 1e-9);
      } else {
        EXPECT_EQ(next.triangle, -1);
      }
    }
    EXPECT_GT(hits, 500);
    EXPECT_GT(skipped, 300);
  }
}

TEST(TriangleBvh, InsideMatchesCgalSideOfTriangleMesh) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.name);
    const TriangleBvh bvh(c.mesh);
    const Peer peer(c.mesh);
    const CGAL::Side_of_triangle_mesh<CGAL::Surface_mesh<K::Point_3>, K> side(peer.sm);
    std::mt19937 rng(3);
    int in = 0, tested = 0;
    double worstWinding = 0;  // distance of the winding number from 0 or 1
    for (int q = 0; q < 4000; ++q) {
      Eigen::Vector3d p = randomPoint(rng, 25);
      if (q % 2) p = c.mesh.vertices[rng() % c.mesh.vertices.size()] + randomPoint(rng, 0.5);
      if (bvh.closestPoint(p).distance < 1e-3) continue;
      ++tested;
      const bool theirs = side(P(p)) == CGAL::ON_BOUNDED_SIDE;
      const double w = bvh.windingNumber(p);
      EXPECT_EQ(bvh.inside(p), theirs) << p.transpose() << " w " << w;
      worstWinding = std::max(worstWinding, std::abs(w - (theirs ? 1 : 0)));
      in += theirs;
    }
    EXPECT_GT(in, 500);
    EXPECT_GT(tested - in, 500);
    EXPECT_LT(worstWinding, 0.05);
    std::printf("%s: winding number within %.2g of 0/1 over %d points\n", c.name, worstWinding, tested);
  }
}

TEST(TriangleBvh, AllHitsMatchCgalIntersections) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.name);
    const TriangleBvh bvh(c.mesh);
    const Peer peer(c.mesh);
    std::mt19937 rng(5);
    int multiple = 0;
    std::vector<int> ours;
    for (int q = 0; q < 2000; ++q) {
      const Eigen::Vector3d a = randomPoint(rng, 25), b = q % 2 ? randomPoint(rng, 25) : Eigen::Vector3d(a + randomPoint(rng, 3));
      std::vector<int> theirs;
      for (const auto& [t, id] : peer.crossings(a, b)) theirs.push_back(id);
      std::sort(theirs.begin(), theirs.end());
      bvh.allHits(a, b, ours);
      ASSERT_EQ(ours, theirs) << q;
      multiple += theirs.size() > 1;
    }
    EXPECT_GT(multiple, 150);
  }
}

TEST(TriangleBvh, RefitAfterTheVerticesMoveAnswersForTheMovedMesh) {
  test::BumpySphere bumpy;
  TriangleMesh m = bumpy.mesh(5);
  TriangleBvh bvh(m);
  // Every vertex moved by up to 0.3 mm (a tenth of an edge or more), then the tree refitted, not rebuilt.
  std::mt19937 rng(6);
  for (auto& v : m.vertices) v += randomPoint(rng, 0.3);
  bvh.refit();
  const Peer peer(m);
  const CGAL::Side_of_triangle_mesh<CGAL::Surface_mesh<K::Point_3>, K> side(peer.sm);
  for (int q = 0; q < 2000; ++q) {
    const Eigen::Vector3d p = m.vertices[rng() % m.vertices.size()] + randomPoint(rng, 1);
    const auto [cp, id] = peer.tree.closest_point_and_primitive(P(p));
    EXPECT_NEAR(bvh.closestPoint(p).distance, std::sqrt(CGAL::to_double(CGAL::squared_distance(cp, P(p)))), 1e-10);
    const Eigen::Vector3d b = p + randomPoint(rng, 3);
    const auto truth = peer.crossings(p, b);
    const SegmentHit hit = bvh.firstHit(p, b);
    ASSERT_EQ(hit.triangle >= 0, !truth.empty()) << q;
    if (!truth.empty()) EXPECT_NEAR(hit.t, truth[0].first, 1e-9);
    if (bvh.closestPoint(p).distance > 1e-3) EXPECT_EQ(bvh.inside(p), side(P(p)) == CGAL::ON_BOUNDED_SIDE) << q;
  }
}

// The side from the closest point's feature: the face, an edge (the points near a vertex reach many edges and
// the vertex itself) or a vertex, each against CGAL's ray casting; undecided only on the surface.
TEST(PseudoNormalSide, MatchesCgalSideOfTriangleMesh) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.name);
    const TriangleBvh bvh(c.mesh);
    const MeshAdjacency adjacency = buildMeshAdjacency(c.mesh);
    const PseudoNormalSide sides(c.mesh, adjacency);
    const Peer peer(c.mesh);
    const CGAL::Side_of_triangle_mesh<CGAL::Surface_mesh<K::Point_3>, K> side(peer.sm);
    std::mt19937 rng(7);
    int features[3] = {0, 0, 0}, undecided = 0, tested = 0;
    for (int q = 0; q < 6000; ++q) {
      Eigen::Vector3d p = randomPoint(rng, 25);
      if (q % 3) p = c.mesh.vertices[rng() % c.mesh.vertices.size()] + randomPoint(rng, q % 3 == 1 ? 0.5 : 0.02);
      const ClosestPoint cp = bvh.closestPoint(p);
      if (cp.distance < 1e-6) continue;
      ++tested;
      int zeros = 0;
      for (int k = 0; k < 3; ++k) zeros += cp.barycentric[k] == 0;
      ++features[zeros];
      const int ours = sides.side(p, cp);
      if (ours == 0) {
        ++undecided;
        continue;
      }
      EXPECT_EQ(ours == 1, side(P(p)) == CGAL::ON_BOUNDED_SIDE) << q << " feature " << zeros;
    }
    EXPECT_GT(features[0], 500);
    EXPECT_GT(features[1], 300);
    EXPECT_GT(features[2], 100);
    EXPECT_LT(undecided, tested / 1000 + 1);
  }
}

// The normals follow the vertices: a sphere turned upside down (its bottom triangles, whose normals pointed down,
// now on top) is judged as it now is once updated.
TEST(PseudoNormalSide, UpdateFollowsMovedVertices) {
  TriangleMesh m = test::octaSphere(4, 10);
  const MeshAdjacency adjacency = buildMeshAdjacency(m);
  PseudoNormalSide sides(m, adjacency);
  for (auto& v : m.vertices) v = Eigen::Vector3d(v.x(), -v.y(), -v.z());  // half a turn about x
  sides.update();
  const TriangleBvh bvh(m);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.3, 0.2, 12), Eigen::Vector3d(0.1, -0.4, -11)})
    EXPECT_EQ(sides.side(p, bvh.closestPoint(p)), -1) << p.transpose();
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.3, 0.2, 8), Eigen::Vector3d(0.1, -0.4, -9)})
    EXPECT_EQ(sides.side(p, bvh.closestPoint(p)), 1) << p.transpose();
}

// Its speed on a 524,288-triangle sphere: tools/bench/bvh_bench.cpp.

}  // namespace
}  // namespace bf
