// The tetrahedra and surface of a prism slab from its refinement
// (prism_slab.h): column by column, each convex prism over a section
// triangle (and, with three layers, over each face of M) has its boundary
// triangulated and is coned from its centroid.  Walls are fanned from the
// lower vertex id whichever column walks them, and the middle layer's sides
// are split from the lower refinement index, so that neighbouring columns
// conform without any global bookkeeping.
#include "reconstruct/prism_refinement.h"

#include <array>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/edge_key.h"

namespace bf::prism {

Result<PrismSlab> buildSlab(const PrismSection* const sections[2], Refinement& r, int firstNewId, bool threeLayers) {
  const PrismSection& A = *sections[0];
  const PrismSection& B = *sections[1];
  PrismSlab out;
  const double zA = A.offset, zB = B.offset;
  const double zm = 0.5 * (zA + zB);
  const double zTop[2] = {threeLayers ? zA + (zB - zA) / 3.0 : zm, threeLayers ? zA + 2.0 * (zB - zA) / 3.0 : zm};
  CdtPlus& cdt = r.cdt;

  HandleMap<CdtPlus::Vertex_handle, int> mid[2];
  // The copy of a refinement vertex at layer `side`'s height (one copy when
  // the layers meet at mid-height).
  auto midId = [&](CdtPlus::Vertex_handle v, int side) {
    auto& map = mid[threeLayers ? side : 0];
    auto [it, fresh] = map.emplace(v, firstNewId + static_cast<int>(out.newPoints.size()));
    if (fresh) out.newPoints.emplace_back(CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y()), zTop[side]);
    return it->second;
  };
  auto position = [&](int g, const PrismSection& s) -> Eigen::Vector3d {
    if (g >= firstNewId) return out.newPoints[g - firstNewId];
    const Eigen::Vector2d& p = (*s.points)[g - s.base];
    return {p.x(), p.y(), s.offset};
  };
  auto chain = [&](int p, int q, int side) {
    std::vector<int> ids;
    for (auto h : r.chainHandles(p, q)) ids.push_back(midId(h, side));
    return ids;
  };
  // The wall under (A) or over (B) the section edge p -> q, as triangles
  // facing right of p -> q.  The same edge gives the same triangles from
  // either column, so neighbouring columns conform.
  auto wall = [&](int p, int q, bool below, std::vector<std::array<int, 3>>& tris) {
    // Fanned from the lower id whichever way the edge is walked.
    const bool flip = p > q;
    if (flip) std::swap(p, q);
    const std::vector<int> c = chain(p, q, below ? 0 : 1);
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
  auto point3 = [&](const Eigen::Vector3d& p) { return K::Point_3(p.x(), p.y(), p.z()); };
  // Tetrahedra coning a closed convex cell's outward boundary from a point inside.
  auto cone = [&](const std::vector<std::array<int, 3>>& boundary, int centre, const PrismSection& s) -> bool {
    const K::Point_3 pc3 = point3(position(centre, s));
    for (const auto& b : boundary) {
      // Exact orientation: slivers from nearly coincident crossings are
      // thin but valid; only a flat tetrahedron is an error.
      const auto o =
          CGAL::orientation(point3(position(b[0], s)), point3(position(b[1], s)), point3(position(b[2], s)), pc3);
      if (o == CGAL::COPLANAR) return false;
      if (o == CGAL::POSITIVE)
        out.tets.push_back({b[0], b[1], b[2], centre});
      else
        out.tets.push_back({b[0], b[2], b[1], centre});
    }
    return true;
  };
  const std::string where = "mid-height prisms between sections at " + std::to_string(A.offset) + " and " +
                            std::to_string(B.offset) + " mm: a degenerate column";

  // Refinement faces: tops of A's columns, bottoms of B's; what the middle
  // layer (or, with two layers, the other section) does not cover is surface.
  std::vector<std::vector<std::array<int, 3>>> capOf[2];
  capOf[0].resize(A.triangles.size());
  capOf[1].resize(B.triangles.size());
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    const auto ia = r.owner[0].find(f), ib = r.owner[1].find(f);
    const int ta = ia == r.owner[0].end() ? -1 : ia->second;
    const int tb = ib == r.owner[1].end() ? -1 : ib->second;
    const bool covered = threeLayers ? r.inM(f) : (ta >= 0 && tb >= 0);
    if (ta < 0 && tb < 0 && !covered) continue;
    auto up = [&](int side) {  // ccw: facing +w
      return std::array<int, 3>{midId(f->vertex(0), side), midId(f->vertex(1), side), midId(f->vertex(2), side)};
    };
    const std::array<int, 3> upA = ta >= 0 ? up(0) : std::array<int, 3>{}, upB = tb >= 0 ? up(1) : std::array<int, 3>{};
    if (ta >= 0) capOf[0][ta].push_back(upA);
    if (tb >= 0) capOf[1][tb].push_back(upB);
    if (ta >= 0 && !covered) out.faces.push_back(upA);                    // solid below
    if (tb >= 0 && !covered) out.faces.push_back({upB[0], upB[2], upB[1]});  // solid above
    if (!threeLayers || !covered) continue;
    // The middle layer over f: a triangular prism between z1 and z2, its
    // sides split by the diagonal from the lower-index vertex's bottom (the
    // same split from the prism across the edge), coned from its centre.
    // A bridge's middle is surface where no section's solid lies under (over) it.
    const std::array<int, 3> downM = ta >= 0 ? std::array<int, 3>{upA[0], upA[2], upA[1]}
                                             : std::array<int, 3>{midId(f->vertex(0), 0), midId(f->vertex(2), 0),
                                                                  midId(f->vertex(1), 0)};
    const std::array<int, 3> upM = tb >= 0 ? upB : up(1);
    if (ta < 0) out.faces.push_back(downM);
    if (tb < 0) out.faces.push_back(upM);
    std::vector<std::array<int, 3>> boundary{downM, upM};
    for (int i = 0; i < 3; ++i) {
      auto va = f->vertex(i), vb = f->vertex((i + 1) % 3);
      const int a1 = midId(va, 0), b1 = midId(vb, 0), a2 = midId(va, 1), b2 = midId(vb, 1);
      std::array<int, 3> t1, t2;
      if (r.idx(va) < r.idx(vb)) {
        t1 = {a1, b1, b2};
        t2 = {a1, b2, a2};
      } else {
        t1 = {a1, b1, a2};
        t2 = {b1, b2, a2};
      }
      boundary.push_back(t1);
      boundary.push_back(t2);
      auto across = f->neighbor((i + 2) % 3);  // the face across edge (va, vb)
      if (cdt.is_infinite(across) || !r.inM(across)) {
        out.faces.push_back(t1);
        out.faces.push_back(t2);
      }
    }
    const Eigen::Vector2d c2 =
        (toEigen(f->vertex(0)->point()) + toEigen(f->vertex(1)->point()) + toEigen(f->vertex(2)->point())) / 3.0;
    const int centre = firstNewId + static_cast<int>(out.newPoints.size());
    out.newPoints.emplace_back(c2.x(), c2.y(), 0.5 * (zTop[0] + zTop[1]));
    if (!cone(boundary, centre, A)) return Result<PrismSlab>::fail(where);
  }

  for (int side = 0; side < 2; ++side) {
    const PrismSection& s = *sections[side];
    const bool below = side == 0;  // A's columns lie below the middle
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
      out.newPoints.emplace_back(c2.x(), c2.y(), 0.5 * (s.offset + zTop[side]));
      if (!cone(boundary, centre, s)) return Result<PrismSlab>::fail(where);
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

}  // namespace bf::prism
