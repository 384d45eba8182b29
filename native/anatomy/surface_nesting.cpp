// Nesting of two closed surfaces with CGAL (see surface_nesting.h).
//
// One AABB tree over the outer surface's faces (Surface_mesh) serves the
// three queries: closest point (distance), ray casting (Side_of_triangle_mesh
// built on that tree) and triangle intersection.  Queries on a built tree are
// read-only, so the inner vertices and triangles are split over the cores.
#include "anatomy/surface_nesting.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <thread>

#include "core/parallel.h"

namespace bf {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Side = CGAL::Side_of_triangle_mesh<Mesh, K>;
using Tree = Side::AABB_tree;

Point toPoint(const Eigen::Vector3d& v) { return Point(v.x(), v.y(), v.z()); }

// Through PMP's soup conversion: Surface_mesh::add_face alone refuses faces
// that arrive in an order that pinches a vertex for a while.
Result<Mesh> toSurfaceMesh(const TriangleMesh& m) {
  std::vector<Point> points;
  points.reserve(m.vertices.size());
  for (const auto& v : m.vertices) points.push_back(toPoint(v));
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(m.triangles.size());
  for (const auto& t : m.triangles)
    faces.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2])});
  if (!PMP::is_polygon_soup_a_polygon_mesh(faces))
    return Result<Mesh>::fail("outer surface is not an oriented 2-manifold (an edge in more than two triangles, "
                              "used twice the same way, or a pinched vertex)");
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, faces, mesh);
  if (!CGAL::is_closed(mesh)) return Result<Mesh>::fail("outer surface is not closed (it has boundary edges)");
  return mesh;
}

// Splits [0, n) into one range per core and runs `body(begin, end, part)` on each.
void forRanges(size_t n, unsigned parts, const std::function<void(size_t, size_t, unsigned)>& body) {
  std::vector<std::function<void()>> tasks;
  for (unsigned p = 0; p < parts; ++p)
    tasks.push_back([&, p] { body(n * p / parts, n * (p + 1) / parts, p); });
  parallelInvoke(tasks);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  const size_t k = static_cast<size_t>(std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

}  // namespace

Result<SurfaceNesting> measureNesting(const TriangleMesh& inner, const TriangleMesh& outer,
                                      const std::vector<uint8_t>& innerMask, double onToleranceMm) {
  using Fail = Result<SurfaceNesting>;
  if (auto s = validateTriangleMesh(inner); !s) return Fail::fail("inner surface: " + s.message());
  if (auto s = validateTriangleMesh(outer); !s) return Fail::fail("outer surface: " + s.message());
  if (!innerMask.empty() && innerMask.size() != inner.vertices.size())
    return Fail::fail("nesting: the mask has " + std::to_string(innerMask.size()) + " flags for " +
                      std::to_string(inner.vertices.size()) + " inner vertices");
  if (outer.triangles.empty()) return Fail::fail("outer surface has no triangle");
  if (!(onToleranceMm >= 0)) return Fail::fail("nesting: the on-surface tolerance must be >= 0 mm");
  auto mesh = toSurfaceMesh(outer);
  if (!mesh) return Fail::failFrom(mesh);
  Tree tree(faces(*mesh).first, faces(*mesh).second, *mesh);
  tree.build();
  tree.accelerate_distance_queries();
  const Side side(tree);
  auto counted = [&](size_t v) { return innerMask.empty() || innerMask[v] == 1; };

  const unsigned parts = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  const size_t nv = inner.vertices.size();
  std::vector<double> signedMm(nv, 0.0);
  forRanges(nv, parts, [&](size_t begin, size_t end, unsigned) {
    for (size_t v = begin; v < end; ++v) {
      if (!counted(v)) continue;
      const Point p = toPoint(inner.vertices[v]);
      const double d = std::sqrt(tree.squared_distance(p));
      const CGAL::Bounded_side where = side(p);
      signedMm[v] = where == CGAL::ON_BOUNDED_SIDE ? d : where == CGAL::ON_UNBOUNDED_SIDE ? -d : 0.0;
    }
  });

  SurfaceNesting n;
  std::vector<double> distances;
  distances.reserve(nv);
  for (size_t v = 0; v < nv; ++v) {
    if (!counted(v)) continue;
    ++n.vertices;
    const double d = signedMm[v];
    distances.push_back(d);
    if (std::abs(d) <= onToleranceMm) ++n.on;
    else if (d < 0) ++n.outside;
  }
  if (!distances.empty()) {
    n.minMm = *std::min_element(distances.begin(), distances.end());
    n.p1Mm = percentile(distances, 0.01);
    n.medianMm = percentile(distances, 0.5);
  }

  // Any point of a triangle is within its longest edge of each of its
  // vertices, so a triangle all of whose vertices are farther than that from
  // the outer surface cannot meet it.
  std::vector<int> crossings(parts, 0);
  forRanges(inner.triangles.size(), parts, [&](size_t begin, size_t end, unsigned part) {
    for (size_t t = begin; t < end; ++t) {
      const auto& f = inner.triangles[t];
      if (!counted(f[0]) || !counted(f[1]) || !counted(f[2])) continue;
      const Eigen::Vector3d &a = inner.vertices[f[0]], &b = inner.vertices[f[1]], &c = inner.vertices[f[2]];
      const double longest = std::max({(a - b).norm(), (b - c).norm(), (c - a).norm()});
      const double nearest = std::min({std::abs(signedMm[f[0]]), std::abs(signedMm[f[1]]), std::abs(signedMm[f[2]])});
      if (nearest > longest) continue;
      const K::Triangle_3 triangle(toPoint(a), toPoint(b), toPoint(c));
      if (triangle.is_degenerate()) continue;  // a degenerate triangle has no side to cross with
      if (tree.do_intersect(triangle)) ++crossings[part];
    }
  });
  for (int c : crossings) n.crossingTriangles += c;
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
