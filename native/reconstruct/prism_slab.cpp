// Mid-height prisms for one slab (see prism_slab.h).  The refinement at
// mid-height is CGAL's constrained triangulation with intersecting
// constraints in exact arithmetic (Epeck, Exact_intersections_tag: crossing
// points lie exactly on both edges, so each section triangle is exactly a
// union of refinement faces), wrapped in Constrained_triangulation_plus_2,
// which keeps for each inserted edge the chain of vertices that subdivide
// it.  Coordinates are rounded to double only on output.
#include "reconstruct/prism_slab.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include <Eigen/Geometry>

namespace bf {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_2<K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_intersections_tag>;
using CdtPlus = CGAL::Constrained_triangulation_plus_2<Cdt>;

inline std::uint64_t edgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

double orient2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

}  // namespace

Result<PrismSlab> prismSlab(const PrismSection& A, const PrismSection& B, int firstNewId) {
  PrismSlab out;
  const double zm = 0.5 * (A.offset + B.offset);
  const PrismSection* sections[2] = {&A, &B};

  CdtPlus cdt;
  struct Chain {
    CdtPlus::Constraint_id id;
    int first;  // global id the chain starts at
  };
  std::unordered_map<std::uint64_t, Chain> chains;  // section edge (global ids) -> its chain at mid-height
  for (const PrismSection* s : sections)
    for (const auto& t : s->triangles)
      for (int i = 0; i < 3; ++i) {
        const int a = t[i], b = t[(i + 1) % 3];
        const int ga = s->base + a, gb = s->base + b;
        if (chains.count(edgeKey(ga, gb))) continue;
        const Eigen::Vector2d& pa = (*s->points)[a];
        const Eigen::Vector2d& pb = (*s->points)[b];
        auto id = cdt.insert_constraint(K::Point_2(pa.x(), pa.y()), K::Point_2(pb.x(), pb.y()));
        chains.emplace(edgeKey(ga, gb), Chain{id, ga});
      }
  if (cdt.number_of_faces() == 0) return out;

  std::unordered_map<CdtPlus::Vertex_handle, int> mid;
  auto midId = [&](CdtPlus::Vertex_handle v) {
    auto [it, fresh] = mid.emplace(v, firstNewId + static_cast<int>(out.newPoints.size()));
    if (fresh) out.newPoints.emplace_back(CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y()), zm);
    return it->second;
  };
  auto position = [&](int g, const PrismSection& s) -> Eigen::Vector3d {
    if (g >= firstNewId) return out.newPoints[g - firstNewId];
    const Eigen::Vector2d& p = (*s.points)[g - s.base];
    return {p.x(), p.y(), s.offset};
  };
  // The refinement's vertices along a section edge, from global id p to q.
  auto chainHandles = [&](int p, int q) {
    const Chain& c = chains.at(edgeKey(p, q));
    std::vector<CdtPlus::Vertex_handle> hs(cdt.vertices_in_constraint_begin(c.id), cdt.vertices_in_constraint_end(c.id));
    if (c.first != p) std::reverse(hs.begin(), hs.end());
    return hs;
  };
  auto chain = [&](int p, int q) {
    std::vector<int> ids;
    for (auto h : chainHandles(p, q)) ids.push_back(midId(h));
    return ids;
  };
  // The wall under (A) or over (B) the section edge p -> q, as triangles
  // facing right of p -> q.  The same edge gives the same triangles from
  // either column, so neighbouring columns conform.
  auto wall = [&](int p, int q, bool below, std::vector<std::array<int, 3>>& tris) {
    // Fanned from the lower id whichever way the edge is walked.
    const bool flip = p > q;
    if (flip) std::swap(p, q);
    const std::vector<int> c = chain(p, q);
    const size_t n = c.size() - 1;
    const size_t first = tris.size();
    if (below) {
      tris.push_back({p, q, c[n]});
      for (size_t i = 0; i < n; ++i) tris.push_back({p, c[i + 1], c[i]});
    } else {
      tris.push_back({c[n], q, p});
      for (size_t i = 0; i < n; ++i) tris.push_back({c[i], c[i + 1], p});
    }
    if (flip)
      for (size_t i = first; i < tris.size(); ++i) std::swap(tris[i][1], tris[i][2]);
  };

  // Refinement faces: tops of A's columns, bottoms of B's; the symmetric
  // difference is surface.
  // Which section triangle each refinement face lies in, combinatorially:
  // from the faces just inside each triangle's edges, flood across the
  // refinement's edges that are not pieces of that section's edges (a
  // point location of the face centroid can err on slivers along an edge).
  std::unordered_map<CdtPlus::Face_handle, int> owner[2];
  for (int side = 0; side < 2; ++side) {
    const PrismSection& s = *sections[side];
    std::unordered_set<std::uint64_t> pieces;  // sub-edges of this section's edges, as mid-height ids
    std::vector<CdtPlus::Face_handle> queue;
    for (size_t ti = 0; ti < s.triangles.size(); ++ti) {
      std::array<int, 3> t = s.triangles[ti];
      const auto& P = *s.points;
      if (orient2d(P[t[0]], P[t[1]], P[t[2]]) < 0) std::swap(t[1], t[2]);
      for (int i = 0; i < 3; ++i) {
        const auto hs = chainHandles(s.base + t[i], s.base + t[(i + 1) % 3]);
        for (size_t j = 0; j + 1 < hs.size(); ++j) {
          pieces.insert(edgeKey(midId(hs[j]), midId(hs[j + 1])));
          CdtPlus::Face_handle f;
          int e;
          if (!cdt.is_edge(hs[j], hs[j + 1], f, e)) continue;
          // The face to the left of hs[j] -> hs[j + 1] (inside the ccw triangle).
          if (f->vertex(CdtPlus::ccw(e)) != hs[j]) f = f->neighbor(e);
          if (owner[side].emplace(f, static_cast<int>(ti)).second) queue.push_back(f);
        }
      }
    }
    while (!queue.empty()) {
      auto f = queue.back();
      queue.pop_back();
      const int t = owner[side].at(f);
      for (int e = 0; e < 3; ++e) {
        if (pieces.count(edgeKey(midId(f->vertex(CdtPlus::cw(e))), midId(f->vertex(CdtPlus::ccw(e)))))) continue;
        auto g = f->neighbor(e);
        if (cdt.is_infinite(g)) continue;
        if (owner[side].emplace(g, t).second) queue.push_back(g);
      }
    }
  }
  std::vector<std::vector<std::array<int, 3>>> capOf[2];
  capOf[0].resize(A.triangles.size());
  capOf[1].resize(B.triangles.size());
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    const auto ia = owner[0].find(f), ib = owner[1].find(f);
    const int ta = ia == owner[0].end() ? -1 : ia->second;
    const int tb = ib == owner[1].end() ? -1 : ib->second;
    if (ta < 0 && tb < 0) continue;
    const std::array<int, 3> up{midId(f->vertex(0)), midId(f->vertex(1)), midId(f->vertex(2))};  // ccw: +w
    if (ta >= 0) capOf[0][ta].push_back(up);
    if (tb >= 0) capOf[1][tb].push_back(up);
    if (ta >= 0 && tb < 0) out.faces.push_back(up);                    // solid below
    if (tb >= 0 && ta < 0) out.faces.push_back({up[0], up[2], up[1]});  // solid above
  }

  for (int side = 0; side < 2; ++side) {
    const PrismSection& s = *sections[side];
    const bool below = side == 0;  // A's columns lie below mid-height
    std::unordered_map<std::uint64_t, int> third;  // contour edge -> the third vertex of its internal triangle
    for (size_t ti = 0; ti < s.triangles.size(); ++ti) {
      std::array<int, 3> t = s.triangles[ti];
      const auto& P = *s.points;
      if (orient2d(P[t[0]], P[t[1]], P[t[2]]) < 0) std::swap(t[1], t[2]);
      for (int i = 0; i < 3; ++i) third[edgeKey(t[i], t[(i + 1) % 3])] = t[(i + 2) % 3];
      const std::array<int, 3> g{s.base + t[0], s.base + t[1], s.base + t[2]};
      // The section triangle, outward (down for A, up for B): cancels with
      // the slab on the other side of the plane, or caps the stack.
      if (below)
        out.faces.push_back({g[0], g[2], g[1]});
      else
        out.faces.push_back(g);
      // The column: a convex prism over t, coned from its centre.
      std::vector<std::array<int, 3>> boundary = capOf[side][ti];
      boundary.push_back(g);
      for (int i = 0; i < 3; ++i) wall(g[i], g[(i + 1) % 3], below, boundary);
      const Eigen::Vector2d c2 = (P[t[0]] + P[t[1]] + P[t[2]]) / 3.0;
      const int centre = firstNewId + static_cast<int>(out.newPoints.size());
      out.newPoints.emplace_back(c2.x(), c2.y(), 0.5 * (s.offset + zm));
      const Eigen::Vector3d pc = out.newPoints.back();
      auto point3 = [&](int g) {
        const Eigen::Vector3d p = position(g, s);
        return K::Point_3(p.x(), p.y(), p.z());
      };
      const K::Point_3 pc3(pc.x(), pc.y(), pc.z());
      for (const auto& b : boundary) {
        // Exact orientation: slivers from nearly coincident crossings are
        // thin but valid; only a flat tetrahedron is an error.
        const auto o = CGAL::orientation(point3(b[0]), point3(b[1]), point3(b[2]), pc3);
        if (o == CGAL::COPLANAR)
          return Result<PrismSlab>::fail("mid-height prisms between sections at " + std::to_string(A.offset) +
                                         " and " + std::to_string(B.offset) + " mm: a degenerate column");
        if (o == CGAL::POSITIVE)
          out.tets.push_back({b[0], b[1], b[2], centre});
        else
          out.tets.push_back({b[0], b[2], b[1], centre});
      }
    }
    // Walls along the contours face away from the solid.
    for (const auto& e : s.contourEdges) {
      const auto& P = *s.points;
      const auto found = third.find(edgeKey(e[0], e[1]));
      if (found == third.end())
        return Result<PrismSlab>::fail("mid-height prisms: a contour edge of the section at " +
                                       std::to_string(s.offset) + " mm borders no internal triangle");
      const int c = found->second;
      const bool insideLeft = orient2d(P[e[0]], P[e[1]], P[c]) > 0;
      const int p = s.base + (insideLeft ? e[0] : e[1]), q = s.base + (insideLeft ? e[1] : e[0]);
      wall(p, q, below, out.faces);
    }
  }
  return out;
}

}  // namespace bf
