// Nesting of two closed surfaces with CGAL (see surface_nesting.h).
//
// One AABB tree over the outer surface's triangles, read straight from the
// TriangleMesh through property maps (a Surface_mesh of 2 M faces took
// longer to build than everything else), serves the three queries: closest
// point (distance), ray casting (Side_of_triangle_mesh's, see SideOfTree)
// and triangle intersection.  Queries on a built tree are read-only, so the
// inner vertices and triangles are split over the cores.
//
// Ray casting is the slow query (a ray crosses a folded cortex dozens of
// times), so it is run only where it is needed: a vertex at distance d from
// the outer surface has the whole ball of radius d on its side, so an inner
// neighbour nearer than that — or whose own ball holds it — is on the same
// side.  The sides spread along the inner mesh's edges from the vertices
// that were cast.  On Colin27 before the nesting margin (white crossing the
// pial) that cast 64 K rays for 1.07 M vertices and gave the same counts as a
// ray from every vertex; the distances are then most of the time.
#include "anatomy/surface_nesting.h"

#include <CGAL/AABB_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/internal/Side_of_triangle_mesh/Point_inside_vertical_ray_cast.h>
#include <boost/iterator/counting_iterator.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/parallel.h"
#include "surfaces/mesh_adjacency.h"

namespace bf {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Triangle = K::Triangle_3;

Point toPoint(const Eigen::Vector3d& v) { return Point(v.x(), v.y(), v.z()); }

// Property maps from a triangle's index to its geometry, reading the mesh.
struct TriangleOfIndex {
  using key_type = std::size_t;
  using value_type = Triangle;
  using reference = Triangle;
  using category = boost::readable_property_map_tag;
  const TriangleMesh* mesh = nullptr;
  friend Triangle get(const TriangleOfIndex& m, std::size_t t) {
    const auto& f = m.mesh->triangles[t];
    return Triangle(toPoint(m.mesh->vertices[f[0]]), toPoint(m.mesh->vertices[f[1]]), toPoint(m.mesh->vertices[f[2]]));
  }
};
struct CornerOfIndex {
  using key_type = std::size_t;
  using value_type = Point;
  using reference = Point;
  using category = boost::readable_property_map_tag;
  const TriangleMesh* mesh = nullptr;
  friend Point get(const CornerOfIndex& m, std::size_t t) { return toPoint(m.mesh->vertices[m.mesh->triangles[t][0]]); }
};
using Primitive = CGAL::AABB_primitive<std::size_t, TriangleOfIndex, CornerOfIndex, CGAL::Tag_true, CGAL::Tag_false>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
// Side_of_triangle_mesh's own ray casting on this tree (the class itself
// would instantiate its lazy tree construction from a face graph, which a
// TriangleMesh is not): after the same bounding-box test, a vertical ray
// counted with exact predicates, random rays where it is degenerate.
class SideOfTree {
 public:
  explicit SideOfTree(const Tree& tree) : tree_(tree), box_(tree.bbox()) {}
  CGAL::Bounded_side operator()(const Point& p) const {
    if (p.x() < box_.xmin() || p.x() > box_.xmax() || p.y() < box_.ymin() || p.y() > box_.ymax() ||
        p.z() < box_.zmin() || p.z() > box_.zmax())
      return CGAL::ON_UNBOUNDED_SIDE;
    return CGAL::internal::Point_inside_vertical_ray_cast<K, Tree>()(p, tree_);
  }

 private:
  const Tree& tree_;
  CGAL::Bbox_3 box_;
};

// Closed and consistently oriented: every edge in exactly two triangles, once
// each way (what ray-casting parity needs; a pinched vertex does no harm).
Status checkClosedOriented(const TriangleMesh& m) {
  std::vector<std::uint64_t> edges;  // (min, max) << 1 | (a > b)
  edges.reserve(3 * m.triangles.size());
  for (const auto& f : m.triangles)
    for (int c = 0; c < 3; ++c) {
      const std::uint64_t a = static_cast<std::uint32_t>(f[c]), b = static_cast<std::uint32_t>(f[(c + 1) % 3]);
      edges.push_back(((std::min(a, b) << 32 | std::max(a, b)) << 1) | (a > b ? 1 : 0));
    }
  std::sort(edges.begin(), edges.end());
  for (size_t e = 0; e < edges.size(); e += 2) {
    const bool pair = e + 1 < edges.size() && (edges[e] >> 1) == (edges[e + 1] >> 1) &&
                      (edges[e] & 1) == 0 && (edges[e + 1] & 1) == 1 &&
                      (e + 2 >= edges.size() || (edges[e + 2] >> 1) != (edges[e] >> 1));
    if (!pair) {
      const std::uint64_t key = edges[e] >> 1;
      return Status::fail("outer surface is not closed and oriented: edge " + std::to_string(key >> 32) + "-" +
                          std::to_string(key & 0xffffffffu) + " is not in exactly two triangles, once each way");
    }
  }
  return Status::ok();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  const size_t k = static_cast<size_t>(std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

// Counts, smallest, 1st percentile and median of the counted signed distances.
void summarizeDistances(SurfaceNesting& n, std::vector<double>& distances, double onToleranceMm) {
  n.vertices = static_cast<int>(distances.size());
  for (double d : distances) {
    if (std::abs(d) <= onToleranceMm) ++n.on;
    else if (d < 0) ++n.outside;
  }
  if (!distances.empty()) {
    n.minMm = *std::min_element(distances.begin(), distances.end());
    n.p1Mm = percentile(distances, 0.01);
    n.medianMm = percentile(distances, 0.5);
  }
}

}  // namespace

Result<SurfaceNesting> measureNesting(const TriangleMesh& inner, const TriangleMesh& outer,
                                      const std::vector<uint8_t>& innerMask, double onToleranceMm, bool perVertex) {
  using Fail = Result<SurfaceNesting>;
  if (auto s = validateTriangleMesh(inner); !s) return Fail::fail("inner surface: " + s.message());
  if (auto s = validateTriangleMesh(outer); !s) return Fail::fail("outer surface: " + s.message());
  if (!innerMask.empty() && innerMask.size() != inner.vertices.size())
    return Fail::fail("nesting: the mask has " + std::to_string(innerMask.size()) + " flags for " +
                      std::to_string(inner.vertices.size()) + " inner vertices");
  if (outer.triangles.empty()) return Fail::fail("outer surface has no triangle");
  if (!(onToleranceMm >= 0)) return Fail::fail("nesting: the on-surface tolerance must be >= 0 mm");
  if (auto s = checkClosedOriented(outer); !s) return Fail::failFrom(s);
  Tree tree(boost::counting_iterator<std::size_t>(0), boost::counting_iterator<std::size_t>(outer.triangles.size()),
            TriangleOfIndex{&outer}, CornerOfIndex{&outer});
  tree.build();
  tree.accelerate_distance_queries();
  const SideOfTree side(tree);
  auto counted = [&](size_t v) { return innerMask.empty() || innerMask[v] == 1; };

  const unsigned parts = parallelParts();
  const size_t nv = inner.vertices.size();
  std::vector<double> signedMm(nv, 0.0);
  parallelRanges(nv, [&](size_t begin, size_t end, unsigned) {
    for (size_t v = begin; v < end; ++v)
      if (counted(v)) signedMm[v] = std::sqrt(tree.squared_distance(toPoint(inner.vertices[v])));
  });
  // Sides: cast from a vertex with none yet, then spread along the edges
  // while a ball of known side holds the neighbour (strictly: 1e-9 relative
  // and 1e-12 mm short of its radius, for the rounding of the distances).
  const MeshAdjacency adjacency = buildMeshAdjacency(inner);
  enum : int8_t { kUnknown = 2 };
  std::vector<int8_t> sign(nv, kUnknown);  // +1 inside, -1 outside, 0 on
  std::vector<int> queue;
  auto within = [](double radius, double length) { return length < radius * (1 - 1e-9) - 1e-12; };
  for (size_t seed = 0; seed < nv; ++seed) {
    if (!counted(seed) || sign[seed] != kUnknown) continue;
    const CGAL::Bounded_side where = side(toPoint(inner.vertices[seed]));
    sign[seed] = where == CGAL::ON_BOUNDED_SIDE ? 1 : where == CGAL::ON_UNBOUNDED_SIDE ? -1 : 0;
    if (sign[seed] == 0) continue;
    queue.assign(1, static_cast<int>(seed));
    while (!queue.empty()) {
      const int v = queue.back();
      queue.pop_back();
      for (const int* it = adjacency.neighboursBegin(v); it != adjacency.neighboursEnd(v); ++it) {
        const int w = *it;
        if (sign[w] != kUnknown || !counted(w)) continue;
        const double length = (inner.vertices[v] - inner.vertices[w]).norm();
        if (!within(std::max(signedMm[v], signedMm[w]), length)) continue;
        sign[w] = sign[v];
        queue.push_back(w);
      }
    }
  }
  for (size_t v = 0; v < nv; ++v)
    if (counted(v)) signedMm[v] *= sign[v];
  SurfaceNesting n;
  {
    std::vector<double> distances;
    distances.reserve(nv);
    for (size_t v = 0; v < nv; ++v)
      if (counted(v)) distances.push_back(signedMm[v]);
    summarizeDistances(n, distances, onToleranceMm);
  }

  // Any point of a triangle is within its longest edge of each of its
  // vertices, so a triangle all of whose vertices are farther than that from
  // the outer surface cannot meet it.
  std::vector<int> crossings(parts, 0);
  std::vector<uint8_t> crossingTriangle(perVertex ? inner.triangles.size() : 0, 0);
  parallelRanges(inner.triangles.size(), [&](size_t begin, size_t end, unsigned part) {
    for (size_t t = begin; t < end; ++t) {
      const auto& f = inner.triangles[t];
      if (!counted(f[0]) || !counted(f[1]) || !counted(f[2])) continue;
      const Eigen::Vector3d &a = inner.vertices[f[0]], &b = inner.vertices[f[1]], &c = inner.vertices[f[2]];
      const double longest = std::max({(a - b).norm(), (b - c).norm(), (c - a).norm()});
      const double nearest = std::min({std::abs(signedMm[f[0]]), std::abs(signedMm[f[1]]), std::abs(signedMm[f[2]])});
      if (nearest > longest) continue;
      const K::Triangle_3 triangle(toPoint(a), toPoint(b), toPoint(c));
      if (triangle.is_degenerate()) continue;  // a degenerate triangle has no side to cross with
      if (tree.do_intersect(triangle)) {
        ++crossings[part];
        if (perVertex) crossingTriangle[t] = 1;
      }
    }
  });
  for (int c : crossings) n.crossingTriangles += c;
  n.surfacesIntersect = n.crossingTriangles > 0;
  if (perVertex) {
    n.signedDistanceMm = std::move(signedMm);
    n.onCrossingTriangle.assign(nv, 0);
    for (size_t t = 0; t < inner.triangles.size(); ++t)
      if (crossingTriangle[t])
        for (int c = 0; c < 3; ++c) n.onCrossingTriangle[inner.triangles[t][c]] = 1;
    n.crossingTriangle = std::move(crossingTriangle);
  }
  return n;
}

SurfaceNesting restrictNesting(const SurfaceNesting& perVertex, const TriangleMesh& inner,
                               const std::vector<uint8_t>& mask, double onToleranceMm) {
  auto counted = [&](size_t v) { return mask.empty() || mask[v] == 1; };
  SurfaceNesting n;
  std::vector<double> distances;
  for (size_t v = 0; v < perVertex.signedDistanceMm.size(); ++v)
    if (counted(v)) distances.push_back(perVertex.signedDistanceMm[v]);
  summarizeDistances(n, distances, onToleranceMm);
  for (size_t t = 0; t < perVertex.crossingTriangle.size(); ++t) {
    const auto& f = inner.triangles[t];
    if (perVertex.crossingTriangle[t] && counted(f[0]) && counted(f[1]) && counted(f[2])) ++n.crossingTriangles;
  }
  n.surfacesIntersect = n.crossingTriangles > 0;
  return n;
}

Json nestingJson(const SurfaceNesting& n) {
  Json j = Json::object();
  j.set("vertices", n.vertices)
      .set("outside", n.outside)
      .set("on", n.on)
      .set("min_mm", n.minMm)
      .set("p1_mm", n.p1Mm)
      .set("median_mm", n.medianMm)
      .set("surfaces_intersect", n.surfacesIntersect)
      .set("crossing_triangles", n.crossingTriangles);
  return j;
}

}  // namespace bf
