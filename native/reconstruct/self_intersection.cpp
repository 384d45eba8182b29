// Self-intersection test of a triangle mesh (see self_intersection.h).
//
// Candidate pairs: triangles whose bounding boxes meet, by CGAL's box
// intersection (Zomorodian & Edelsbrunner 2002, "Fast software for box
// intersection", Int. J. Comput. Geom. Appl. 12).  Each candidate is decided
// with CGAL's exact predicates by the rule of Polygon_mesh_processing::
// does_self_intersect (internal::do_faces_intersect), restated on vertex
// indices:
//  - two triangles sharing an edge intersect only when they are coplanar and
//    lie on the same side of it (they overlap);
//  - sharing one vertex, when the edge of either opposite that vertex meets
//    the other triangle;
//  - otherwise when the triangles meet at all;
//  - a degenerate (collinear) triangle is an intersection by itself.
// Before it, an exact necessary condition in 2D: the pair's projections onto
// the coordinate plane across which the first triangle is widest must meet
// (pairs of nearly coplanar faces, which are most of a surface of walls and
// horizontal faces, defeat the 3D predicates' floating-point filters; their
// projections are decided by the 2D orientation's static filter).
// Two triangles both containing vertices a and b contain the edge ab, so
// counting shared indices is the same test as PMP's halfedge walk; and two
// triangles whose boxes are apart cannot meet, so testing more candidates
// than PMP does cannot change the answer.  PMP itself is not used because it
// needs a halfedge Surface_mesh of the whole surface, whose construction cost
// as much as the test.
//
// The candidates are split along the axis in which the triangles are thinnest
// relative to the surface (for a surface built slab by slab: the section
// normal) into parts of about 32K triangles, swept by one thread per core; a
// triangle goes into every part its box reaches, so two boxes that meet share
// a part.  Small parts keep the sweep in cache and balance the threads (on
// Colin27's pial, 1 M triangles: 3.2 s CPU against 3.6 s for one part per core).
#include "reconstruct/self_intersection.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <string>
#include <unordered_set>
#include <vector>

#include "core/parallel.h"

namespace bf {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;

// A triangle's bounding box; its id (which box_intersection_d uses to order
// and to skip a box against itself) is the triangle index.
class TriangleBox : public CGAL::Box_intersection_d::Box_d<double, 3, CGAL::Box_intersection_d::ID_NONE> {
 public:
  using Base = CGAL::Box_intersection_d::Box_d<double, 3, CGAL::Box_intersection_d::ID_NONE>;
  using ID = std::size_t;
  TriangleBox() = default;
  TriangleBox(const CGAL::Bbox_3& box, int triangle) : Base(box), triangle_(triangle) {}
  std::size_t id() const { return static_cast<std::size_t>(triangle_); }
  int triangle() const { return triangle_; }

 private:
  int triangle_ = -1;
};

struct Found {};  // thrown out of the box sweep at the first intersection

// The projection of a point onto the coordinate plane across axis `drop`.
K::Point_2 project(const Point& p, int drop) {
  return drop == 0   ? K::Point_2(p.y(), p.z())
         : drop == 1 ? K::Point_2(p.z(), p.x())
                     : K::Point_2(p.x(), p.y());
}

// The axis along which h's normal is largest: across it h projects widest.
int dropAxis(const Point& a, const Point& b, const Point& c) {
  const K::Vector_3 n = CGAL::cross_product(b - a, c - a);
  const double m[3] = {std::abs(n.x()), std::abs(n.y()), std::abs(n.z())};
  return m[0] >= m[1] && m[0] >= m[2] ? 0 : m[1] >= m[2] ? 1 : 2;
}

// Separation in the plane by orientation predicates alone (statically
// filtered; CGAL's 2D do_intersect of triangles falls back to rationals far
// more often): some edge of a proper triangle with all the other points
// strictly on its far side.  Sufficient, and for two triangles also
// necessary (disjoint convex polygons are separated parallel to an edge).
bool outsideAnEdge(const K::Point_2 (&t)[3], const K::Point_2* points, int count) {
  for (int e = 0; e < 3; ++e) {
    const K::Point_2 &a = t[e], &b = t[(e + 1) % 3];
    const int inner = static_cast<int>(CGAL::orientation(a, b, t[(e + 2) % 3]));
    bool all = true;
    for (int i = 0; i < count && all; ++i)
      all = static_cast<int>(CGAL::orientation(a, b, points[i])) == -inner;
    if (all) return true;
  }
  return false;
}
bool trianglesApart(const K::Point_2 (&t)[3], const K::Point_2 (&u)[3]) {
  return outsideAnEdge(t, u, 3) || outsideAnEdge(u, t, 3);
}
bool triangleSegmentApart(const K::Point_2 (&t)[3], const K::Point_2& s0, const K::Point_2& s1) {
  const K::Point_2 s[2] = {s0, s1};
  if (outsideAnEdge(t, s, 2)) return true;
  const auto o = CGAL::orientation(s0, s1, t[0]);
  return o != CGAL::COLLINEAR && CGAL::orientation(s0, s1, t[1]) == o && CGAL::orientation(s0, s1, t[2]) == o;
}

// PMP's do_faces_intersect on indices (see the file comment), after an exact
// necessary condition that is cheap where PMP's predicates are not: on a
// surface of horizontal faces and vertical walls most neighbouring pairs are
// (nearly) coplanar, which no floating-point filter decides, so each would
// be computed in exact arithmetic.  Two sets that meet have projections that
// meet, so projections apart (decided in 2D, where the static filters
// decide) mean no intersection; otherwise the full test runs.
bool trianglesIntersect(const std::array<int, 3>& h, const std::array<int, 3>& g, const std::vector<Point>& p) {
  const int drop = dropAxis(p[h[0]], p[h[1]], p[h[2]]);
  auto q = [&](int i) { return project(p[i], drop); };
  // Shared edge: PMP walks h's edges starting at (h2, h0).
  for (int i = 0; i < 3; ++i) {
    const int a = h[(i + 2) % 3], b = h[i];
    const bool hasA = a == g[0] || a == g[1] || a == g[2], hasB = b == g[0] || b == g[1] || b == g[2];
    if (!hasA || !hasB) continue;
    int d = -1;
    for (int j = 0; j < 3; ++j)
      if (g[j] != a && g[j] != b) d = g[j];
    if (d < 0) d = h[(i + 1) % 3];  // the same triangle twice: its third vertex
    const int c = h[(i + 1) % 3];
    // They meet only if coplanar, in h's plane, which projects one to one
    // where h's projection is a proper triangle: c and d strictly on either
    // side of ab there are on either side in the plane too.
    const auto oc = CGAL::orientation(q(a), q(b), q(c)), od = CGAL::orientation(q(a), q(b), q(d));
    if (oc != CGAL::COLLINEAR && od != CGAL::COLLINEAR && oc != od) return false;
    return CGAL::coplanar(p[b], p[c], p[a], p[d]) && CGAL::coplanar_orientation(p[a], p[b], p[c], p[d]) == CGAL::POSITIVE;
  }
  const K::Point_2 h2[3] = {q(h[0]), q(h[1]), q(h[2])}, g2[3] = {q(g[0]), q(g[1]), q(g[2])};
  const bool hProper = CGAL::orientation(h2[0], h2[1], h2[2]) != CGAL::COLLINEAR;
  const bool gProper = CGAL::orientation(g2[0], g2[1], g2[2]) != CGAL::COLLINEAR;
  // Shared vertex.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (h[i] == g[j]) {
        const int s1a = h[(i + 1) % 3], s1b = h[(i + 2) % 3], s2a = g[(j + 1) % 3], s2b = g[(j + 2) % 3];
        // Each half apart in projection (against a proper triangle) is apart in space.
        const bool apart1 = hProper && triangleSegmentApart(h2, q(s2a), q(s2b));
        const bool apart2 = gProper && triangleSegmentApart(g2, q(s1a), q(s1b));
        const K::Triangle_3 t1(p[h[0]], p[h[1]], p[h[2]]), t2(p[g[0]], p[g[1]], p[g[2]]);
        const K::Segment_3 s1(p[s1a], p[s1b]), s2(p[s2a], p[s2b]);
        return (!apart1 && CGAL::do_intersect(t1, s2)) || (!apart2 && CGAL::do_intersect(t2, s1));
      }
  if (hProper && gProper && trianglesApart(h2, g2)) return false;
  return CGAL::do_intersect(K::Triangle_3(p[h[0]], p[h[1]], p[h[2]]), K::Triangle_3(p[g[0]], p[g[1]], p[g[2]]));
}

}  // namespace

Result<SelfIntersection> meshSelfIntersects(const TriangleMesh& mesh) {
  const int nv = static_cast<int>(mesh.vertices.size());
  std::vector<Point> p;
  p.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) p.emplace_back(v.x(), v.y(), v.z());
  std::vector<TriangleBox> boxes;
  boxes.reserve(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int c = 0; c < 3; ++c)
      if (tri[c] < 0 || tri[c] >= nv)
        return Result<SelfIntersection>::fail("triangle " + std::to_string(t) + " has a vertex index out of range");
    const Point &a = p[tri[0]], &b = p[tri[1]], &c = p[tri[2]];
    if (CGAL::collinear(a, b, c)) return SelfIntersection::found;
    boxes.emplace_back(a.bbox() + b.bbox() + c.bbox(), static_cast<int>(t));
  }
  if (boxes.empty()) return SelfIntersection::none;

  // The split axis: least mean box extent relative to the surface's extent.
  CGAL::Bbox_3 all = boxes.front().bbox();
  double mean[3] = {0, 0, 0};
  for (const auto& b : boxes) {
    all += b.bbox();
    for (int d = 0; d < 3; ++d) mean[d] += b.max_coord(d) - b.min_coord(d);
  }
  int axis = 0;
  double best = 1e300;
  for (int d = 0; d < 3; ++d) {
    const double extent = all.max(d) - all.min(d);
    const double relative = extent > 0 ? mean[d] / extent : 1e300;
    if (relative < best) best = relative, axis = d;
  }
  // Cuts at quantiles of the box centres; part i holds the boxes reaching
  // [cut_i, cut_{i+1}] (closed), so boxes meeting at x both lie in the part
  // whose interval contains x.
  const int parts = static_cast<int>(std::clamp<size_t>(boxes.size() / 32768, 1, 1024));
  std::vector<double> centre(boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i) centre[i] = 0.5 * (boxes[i].min_coord(axis) + boxes[i].max_coord(axis));
  std::sort(centre.begin(), centre.end());
  std::vector<double> cut = {-1e300};
  for (int i = 1; i < parts; ++i) cut.push_back(centre[boxes.size() * i / parts]);
  cut.push_back(1e300);
  std::vector<std::vector<TriangleBox>> part(parts);
  for (const auto& b : boxes) {
    // The first part whose interval reaches up to the box, then on while they start below its top.
    int i = static_cast<int>(std::lower_bound(cut.begin(), cut.end(), b.min_coord(axis)) - cut.begin()) - 1;
    for (i = std::max(i, 0); i < parts && cut[i] <= b.max_coord(axis); ++i) part[i].push_back(b);
  }
  boxes.clear();
  boxes.shrink_to_fit();

  std::atomic<bool> found{false};
  auto sweep = [&](int i) {
    auto test = [&](const TriangleBox& a, const TriangleBox& b) {
      if (found.load(std::memory_order_relaxed)) throw Found{};
      if (trianglesIntersect(mesh.triangles[a.triangle()], mesh.triangles[b.triangle()], p)) {
        found = true;
        throw Found{};
      }
    };
    try {
      // Cutoff 2000 as PMP: below it the sweep scans instead of splitting.
      CGAL::box_self_intersection_d<CGAL::Sequential_tag>(part[i].begin(), part[i].end(), test, std::ptrdiff_t{2000});
    } catch (const Found&) {
    }
  };
  parallelForDynamic(parts, [&](size_t i) { sweep(static_cast<int>(i)); });
  return found.load() ? SelfIntersection::found : SelfIntersection::none;
}

Result<std::vector<int>> selfIntersectingTriangles(const TriangleMesh& mesh, const std::vector<uint8_t>& flagged,
                                                   const std::vector<uint8_t>& others, std::vector<int>* near,
                                                   double reachMm) {
  using R = Result<std::vector<int>>;
  if (flagged.size() != mesh.triangles.size() || (!others.empty() && others.size() != mesh.triangles.size()))
    return R::fail("self-intersection: " + std::to_string(flagged.size()) + " flags for " +
                   std::to_string(mesh.triangles.size()) + " triangles");
  const int nv = static_cast<int>(mesh.vertices.size());
  std::vector<Point> p;
  p.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) p.emplace_back(v.x(), v.y(), v.z());
  // Boxes computed where needed: an array of #T of them costs more to allocate than a check of a few moved
  // vertices' triangles (the nesting repair's).
  auto box = [&](size_t t) {
    const auto& tri = mesh.triangles[t];
    return p[tri[0]].bbox() + p[tri[1]].bbox() + p[tri[2]].bbox();
  };
  std::vector<TriangleBox> all, some;
  std::vector<int> hits;
  double cell = 0;
  const double grow = near ? std::max(reachMm, 0.0) : 0.0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int c = 0; c < 3; ++c)
      if (tri[c] < 0 || tri[c] >= nv) return R::fail("triangle " + std::to_string(t) + " has a vertex index out of range");
    if (!flagged[t]) continue;
    const CGAL::Bbox_3 b = box(t);
    some.emplace_back(b, static_cast<int>(t));
    for (int d = 0; d < 3; ++d) cell = std::max(cell, b.max(d) - b.min(d) + 2 * grow);
    if (CGAL::collinear(p[tri[0]], p[tri[1]], p[tri[2]])) hits.push_back(static_cast<int>(t));
  }
  // The others: only those whose boxes reach a grid cell (no smaller than any flagged box) that a flagged box
  // reaches; any box meeting a flagged one does.
  cell = std::max(cell, 1e-6);
  std::unordered_set<uint64_t> cells;
  auto forCells = [&](const CGAL::Bbox_3& b, const auto& f) {
    const int64_t lo[3] = {static_cast<int64_t>(std::floor(b.xmin() / cell)), static_cast<int64_t>(std::floor(b.ymin() / cell)),
                           static_cast<int64_t>(std::floor(b.zmin() / cell))};
    const int64_t hi[3] = {static_cast<int64_t>(std::floor(b.xmax() / cell)), static_cast<int64_t>(std::floor(b.ymax() / cell)),
                           static_cast<int64_t>(std::floor(b.zmax() / cell))};
    for (int64_t x = lo[0]; x <= hi[0]; ++x)
      for (int64_t y = lo[1]; y <= hi[1]; ++y)
        for (int64_t z = lo[2]; z <= hi[2]; ++z)
          if (f((static_cast<uint64_t>(x & 0x1fffff) << 42) | (static_cast<uint64_t>(y & 0x1fffff) << 21) |
                static_cast<uint64_t>(z & 0x1fffff)))
            return;
  };
  for (const auto& b : some) {
    const CGAL::Bbox_3 reached(b.min_coord(0) - grow, b.min_coord(1) - grow, b.min_coord(2) - grow,
                               b.max_coord(0) + grow, b.max_coord(1) + grow, b.max_coord(2) + grow);
    forCells(reached, [&](uint64_t k) { cells.insert(k); return false; });
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!flagged[t] && !others.empty() && !others[t]) continue;
    const CGAL::Bbox_3 b = box(t);
    bool reaches = false;
    forCells(b, [&](uint64_t k) { return reaches = cells.count(k) > 0; });
    if (reaches) all.emplace_back(b, static_cast<int>(t));
  }
  if (near) {
    near->clear();
    for (const auto& b : all) near->push_back(b.triangle());
  }
  // The flagged boxes in slabs along x, one per core, each swept against the boxes that reach its slab (the
  // sweep sorts its ranges in place, so each has its own copy).
  const unsigned parts = some.size() >= 4096 ? parallelParts() : 1;
  std::sort(some.begin(), some.end(),
            [](const TriangleBox& a, const TriangleBox& b) { return a.min_coord(0) < b.min_coord(0); });
  std::vector<std::vector<int>> partHits(parts);
  std::vector<std::function<void()>> sweeps;
  for (unsigned k = 0; k < parts; ++k)
    sweeps.push_back([&, k] {
      const size_t begin = some.size() * k / parts, end = some.size() * (k + 1) / parts;
      if (begin == end) return;
      double lo = some[begin].min_coord(0), hi = lo;
      for (size_t i = begin; i < end; ++i) hi = std::max(hi, some[i].max_coord(0));
      std::vector<TriangleBox> mine(some.begin() + static_cast<long>(begin), some.begin() + static_cast<long>(end));
      std::vector<TriangleBox> theirs;
      for (const auto& b : all)
        if (b.max_coord(0) >= lo && b.min_coord(0) <= hi) theirs.push_back(b);
      CGAL::box_intersection_d<CGAL::Sequential_tag>(
          mine.begin(), mine.end(), theirs.begin(), theirs.end(), [&](const TriangleBox& a, const TriangleBox& b) {
            if (a.triangle() == b.triangle()) return;
            if (trianglesIntersect(mesh.triangles[a.triangle()], mesh.triangles[b.triangle()], p)) {
              partHits[k].push_back(a.triangle());
              partHits[k].push_back(b.triangle());
            }
          });
    });
  parallelInvoke(sweeps);
  for (const auto& h : partHits) hits.insert(hits.end(), h.begin(), h.end());
  std::sort(hits.begin(), hits.end());
  hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
  return hits;
}

}  // namespace bf
