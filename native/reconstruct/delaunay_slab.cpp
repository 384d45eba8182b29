// Pass 2: the Delaunay slab between two adjacent sections (see
// delaunay_slab.h; Boissonnat 1988, Boissonnat & Geiger 1993, Geiger's NUAGES).
//
// Coordinates inside: (u, v, offset) of the section frame, mm; the frame is
// orthonormal and right-handed, so orientation and volume carry over to world.
#include "reconstruct/delaunay_slab.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

#include "core/edge_key.h"
#include "reconstruct/region_graph.h"
#include "reconstruct/slab_repair.h"

namespace bf {
namespace {

using namespace delaunay_slab;
using section_triangulation::Point2;
using Point3 = section_triangulation::K::Point_3;

// Whether a slab's lateral surface (its faces off the section planes) is a
// union of planar pieces: every connected piece is a sphere with holes, the
// holes being the slab's contours, so that V - E + F = 2 - (its contours)
// for each.  A Delaunay slab that is not has a tunnel between its two
// planes, or a closed bubble, which the sections do not show.
bool planarPatches(const std::vector<std::array<int, 3>>& faces,
                   const std::function<bool(const std::array<int, 3>&)>& inPlane,
                   const std::vector<const std::vector<int>*>& contours,
                   const std::vector<int>& contourBase) {
  LateralPieces lateral(faces, inPlane);
  const long chi = static_cast<long>(lateral.ids.size()) - static_cast<long>(lateral.edges.size()) +
                   static_cast<long>(lateral.faces.size());
  std::vector<long> holes(lateral.ids.size(), 0);  // per piece (its root): the contours on it
  for (size_t c = 0; c < contours.size(); ++c) {
    const int at = lateral.local(contourBase[c] + contours[c]->front());
    if (at >= 0) ++holes[lateral.sets.find(at)];
  }
  long planar = 0;
  for (size_t v = 0; v < lateral.ids.size(); ++v) {
    if (lateral.sets.find(static_cast<int>(v)) != static_cast<int>(v)) continue;
    if (holes[v] == 0) return false;  // a closed piece inside the slab
    planar += 2 - holes[v];
  }
  return chi == planar;
}

enum class Part { None, Contour, Internal, External };

// One slab's construction: the two sections are read only, the slab's own
// mid-height points are numbered from ids.firstNew into `points`.
class SlabBuilder {
 public:
  SlabBuilder(const SlabVertices& ids, int branchingRounds, std::vector<Eigen::Vector3d>& points)
      : ids_(ids), branchingRounds_(branchingRounds), points_(points) {}

  DelaunaySlab build() {
    DelaunaySlab out;
    const SectionMesh& A = *ids_.A;
    const SectionMesh& B = *ids_.B;
    const double zA = A.offset, zB = B.offset, zm = 0.5 * (zA + zB);
    if (A.empty() && B.empty()) return out;  // nothing to tetrahedralise: an empty slab

    std::vector<Eigen::Vector2d> skeleton;
    {
      std::vector<char> overA(A.componentInside.size(), 0), overB(B.componentInside.size(), 0);
      if (!A.empty() && !B.empty()) {
        markOverlap(A, B, overA, overB);
        markOverlap(B, A, overB, overA);
      }
      if (!A.empty()) skeletonPoints(A, B, overA, skeleton);
      if (!B.empty()) skeletonPoints(B, A, overB, skeleton);
    }

    std::vector<std::pair<Point3, int>> pts;
    for (size_t i = 0; i < A.points.size(); ++i)
      pts.emplace_back(Point3(A.points[i].x(), A.points[i].y(), zA), ids_.baseA + static_cast<int>(i));
    for (size_t i = 0; i < B.points.size(); ++i)
      pts.emplace_back(Point3(B.points[i].x(), B.points[i].y(), zB), ids_.baseB + static_cast<int>(i));
    for (const auto& s : skeleton) pts.emplace_back(Point3(s.x(), s.y(), zm), addPoint(s.x(), s.y(), zm));
    out.skeleton = static_cast<int>(skeleton.size());
    out.internal = out.skeleton;

    Dt3 dt;
    dt.insert(pts.begin(), pts.end());
    if (dt.dimension() < 3) return out;
    // A midpoint that landed on an existing point is not a vertex: its id stays unused.

    auto role = [&](int g) { return ids_.side(g) < 0 ? 2 : ids_.side(g); };
    std::vector<Eigen::Vector2d> conflicts;
    auto classify = [&]() {
      conflicts.clear();
      int unresolved = 0;
      for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
        c->info() = 0;
        if (dt.is_infinite(c)) continue;
        int onA[4], onB[4], na = 0, nb = 0;
        Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
        for (int i = 0; i < 4; ++i) {
          const int g = c->vertex(i)->info();
          centroid += 0.25 * position(g);
          const int r = role(g);
          if (r == 0) onA[na++] = g;
          if (r == 1) onB[nb++] = g;
        }
        const Part sA = partStatus(A, ids_.baseA, onA, na), sB = partStatus(B, ids_.baseB, onB, nb);
        // A vertex of the cell in each plane starts the point locations there.
        const int nearA = na > 0 ? onA[0] - ids_.baseA : -1, nearB = nb > 0 ? onB[0] - ids_.baseB : -1;
        bool keep, soft = false;
        if (sA == Part::External || sB == Part::External) {
          keep = false;
          if (sA == Part::Internal || sB == Part::Internal) {
            conflicts.emplace_back(centroid.x(), centroid.y());
            ++unresolved;
          }
        } else if (sA == Part::Internal || sB == Part::Internal) {
          keep = true;
        } else if (sA == Part::Contour && sB == Part::Contour) {
          soft = true;
          // T12 between two contour edges: part of the lateral wall
          // (Boissonnat keeps every tetrahedron without an external edge);
          // where it bridges two objects the repair below takes it out.
          keep = true;
        } else if ((soft = true), centroid.z() != zm) {
          // Touching the planes in vertices or one contour edge, i.e. hanging
          // from mid-height points: a cap or a saddle.  Such a tetrahedron
          // belongs to the solid when it lies over the region of the plane it
          // is nearer to, so the mid-height points end up on the surface with
          // the solid on the side of the section that covers them.
          keep = centroid.z() < zm ? A.inside(centroid.x(), centroid.y(), nearA)
                                   : B.inside(centroid.x(), centroid.y(), nearB);
        } else if (A.empty() || B.empty()) {
          keep = A.empty() ? B.inside(centroid.x(), centroid.y(), nearB)
                           : A.inside(centroid.x(), centroid.y(), nearA);
        } else {
          // Exactly at mid-height (one vertex on each plane, two in between):
          // the section-interpolated signed distance decides.
          const double phi = 0.5 * A.signedDistance(centroid.x(), centroid.y(), nearA) +
                             0.5 * B.signedDistance(centroid.x(), centroid.y(), nearB);
          keep = phi < 0;
        }
        c->info() = (keep ? kKept : 0) | (soft ? kSoft : 0);
      }
      return unresolved;
    };

    // Branching: a tetrahedron joining an internal edge/triangle of one plane
    // to an external one of the other marks where the surface must pass
    // between the branches; a point at mid-height there lets the saddle form
    // between the planes instead of on one of them.
    // Rounds: classify, repair; then insert mid-height points where
    // tetrahedra conflict (internal over external) and, where the repair
    // left a defect, at the centroids of the forced-out tetrahedra around it
    // (a contour edge seeing across an ear of the other contour): the new
    // points give the repair freedom it did not have.
    int unresolved = 0;
    std::vector<Dt3::Cell_handle> scratch;
    std::vector<Dt3::Vertex_handle> defective;
    for (int round = 0;; ++round) {
      unresolved = classify();
      out.repaired += repairSlab(dt, ids_, defective);
      std::vector<Eigen::Vector3d> fresh;
      for (const auto& p : conflicts) fresh.emplace_back(p.x(), p.y(), zm);
      for (auto v : defective) {
        vertexDefects(dt, v, ids_, scratch);
        const bool between = ids_.side(v->info()) < 0;
        for (auto c : scratch) {
          // Around a section vertex the forced-out cells are the obstacle;
          // around a mid-height point (crossing sheets of a saddle, all
          // forced) every cell is split.  The new points go to mid-height.
          if (!between && (c->info() & (kKept | kSoft))) continue;
          Eigen::Vector3d g = Eigen::Vector3d::Zero();
          for (int i = 0; i < 4; ++i)
            g += 0.25 * Eigen::Vector3d(c->vertex(i)->point().x(), c->vertex(i)->point().y(),
                                        c->vertex(i)->point().z());
          g.z() = zm;
          fresh.push_back(g);
        }
      }
      if (fresh.empty() || round >= branchingRounds_) break;
      const size_t before = dt.number_of_vertices();
      Dt3::Cell_handle hint;
      for (const auto& p : fresh) {
        const size_t count = dt.number_of_vertices();
        auto vh = dt.insert(Point3(p.x(), p.y(), p.z()), hint);
        hint = vh->cell();
        if (dt.number_of_vertices() > count) {
          vh->info() = addPoint(p.x(), p.y(), p.z());
          ++out.internal;
        }
      }
      if (dt.number_of_vertices() == before) break;
    }
    // A mid-height point still at a defect (two sheets pinched at it) is
    // taken out again: the cells around it are rebuilt and re-decided.
    for (int again = 0; again < 3; ++again) {
      std::vector<Dt3::Vertex_handle> pinched;
      for (auto v : defective)
        if (ids_.side(v->info()) < 0) pinched.push_back(v);
      if (pinched.empty()) break;
      for (auto v : pinched) dt.remove(v);
      unresolved = classify();
      out.repaired += repairSlab(dt, ids_, defective);
    }
    if (!defective.empty()) out.repaired += repairClusters(dt, ids_, defective);
    out.conflicts = unresolved;
    // Locally valid: no defect left, and no kept tetrahedron whose centroid
    // or mid-height vertex lies farther than the spacing outside both
    // sections in projection (a spike to a branching point or a bridge
    // across a concavity, which no topology count sees; the wall of an
    // oblique surface lies outside both by less).
    bool locallyValid = defective.empty();
    const double reach = std::abs(zB - zA);
    int nearA = -1, nearB = -1;  // the walks start from the last cell's vertices in each plane
    auto far = [&](const Eigen::Vector3d& p) {
      return std::min(A.signedDistance(p.x(), p.y(), nearA), B.signedDistance(p.x(), p.y(), nearB)) > reach;
    };
    for (auto c = dt.finite_cells_begin(); locallyValid && c != dt.finite_cells_end(); ++c) {
      if (!(c->info() & kKept)) continue;
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      for (int i = 0; i < 4; ++i) {
        const int v = c->vertex(i)->info();
        if (role(v) == 0) nearA = v - ids_.baseA;
        if (role(v) == 1) nearB = v - ids_.baseB;
      }
      for (int i = 0; i < 4; ++i) {
        const int v = c->vertex(i)->info();
        g += 0.25 * position(v);
        if (ids_.side(v) < 0 && far(position(v))) locallyValid = false;
      }
      if (far(g)) locallyValid = false;
    }

    for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
      if (!(c->info() & kKept)) continue;
      std::array<int, 4> t;
      for (int i = 0; i < 4; ++i) t[i] = c->vertex(i)->info();
      out.tets.push_back(t);
      for (int i = 0; i < 4; ++i) {
        auto nb = c->neighbor(i);
        if (!dt.is_infinite(nb) && (nb->info() & kKept)) continue;
        int f[3], m = 0;
        for (int j = 0; j < 4; ++j)
          if (j != i) f[m++] = j;
        // Outward: the opposite vertex must lie on the negative side.  Finite
        // cells are positively oriented, so the ascending triple has vertex i
        // on its positive side exactly when i is odd (no predicate needed).
        if (i % 2 == 1) std::swap(f[1], f[2]);
        out.faces.push_back({c->vertex(f[0])->info(), c->vertex(f[1])->info(), c->vertex(f[2])->info()});
      }
    }
    out.checked = true;
    out.stands = locallyValid && carriesSections(out.faces) && planarLateralPieces(out.faces);
    return out;
  }

 private:
  // Status of the face, edge or vertex a tetrahedron has in one section plane.
  Part partStatus(const SectionMesh& s, int base, const int* ids, int count) const {
    if (count < 2) return Part::None;
    if (count == 2) {
      if (s.contourEdges.count(edgeKey(ids[0] - base, ids[1] - base))) return Part::Contour;
      const Eigen::Vector3d m = 0.5 * (position(ids[0]) + position(ids[1]));
      return s.inside(m.x(), m.y(), ids[0] - base) ? Part::Internal : Part::External;
    }
    const Eigen::Vector3d c = (position(ids[0]) + position(ids[1]) + position(ids[2])) / 3.0;
    return s.inside(c.x(), c.y(), ids[0] - base) ? Part::Internal : Part::External;
  }

  // Regions of `self` meeting no region of the same kind in `other` (a
  // contour or hole that appears or vanishes): their internal Voronoi
  // skeleton goes to mid-height, so the region is capped between the planes
  // instead of coned down to a far contour vertex.
  void skeletonPoints(const SectionMesh& self, const SectionMesh& other, std::vector<char>& overlap,
                      std::vector<Eigen::Vector2d>& out) const {
    for (auto f = self.dt->finite_faces_begin(); f != self.dt->finite_faces_end(); ++f) {
      if (f->info() == 0 || overlap[f->info()]) continue;
      const Point2 cc =
          CGAL::circumcenter(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
      if (self.componentAt(cc.x(), cc.y()) == f->info()) {
        out.emplace_back(cc.x(), cc.y());
      } else {
        const Point2 g = CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
        out.emplace_back(g.x(), g.y());
      }
    }
  }

  void markOverlap(const SectionMesh& from, const SectionMesh& to, std::vector<char>& overFrom,
                   std::vector<char>& overTo) const {
    for (auto f = from.dt->finite_faces_begin(); f != from.dt->finite_faces_end(); ++f) {
      const Point2 g = CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
      const int c = to.componentAt(g.x(), g.y());
      if (from.componentInside[f->info()] == to.componentInside[c]) {
        overFrom[f->info()] = 1;
        overTo[c] = 1;
      }
    }
  }

  // The slab closes against the next one: its faces in the section planes are exactly the two sections'
  // internal triangles.
  bool carriesSections(const std::vector<std::array<int, 3>>& faces) const {
    std::vector<std::array<int, 3>> have, want;
    for (auto t : faces)
      if (inPlane(t)) {
        std::sort(t.begin(), t.end());
        have.push_back(t);
      }
    for (int side : {0, 1})
      for (auto t : ids_.plane(side)->inner) {
        for (int& x : t) x += ids_.base(side);
        std::sort(t.begin(), t.end());
        want.push_back(t);
      }
    std::sort(have.begin(), have.end());
    std::sort(want.begin(), want.end());
    return have == want;
  }

  bool planarLateralPieces(const std::vector<std::array<int, 3>>& faces) const {
    std::vector<const std::vector<int>*> contours;
    std::vector<int> bases;
    for (int side : {0, 1})
      for (const auto& c : ids_.plane(side)->contours) {
        contours.push_back(&c);
        bases.push_back(ids_.base(side));
      }
    return planarPatches(
        faces, [&](const std::array<int, 3>& t) { return inPlane(t); }, contours, bases);
  }

  bool inPlane(const std::array<int, 3>& t) const {
    const int s = ids_.side(t[0]);
    return s >= 0 && s == ids_.side(t[1]) && s == ids_.side(t[2]);
  }

  Eigen::Vector3d position(int g) const {
    const int s = ids_.side(g);
    if (s < 0) return points_[g - ids_.firstNew];
    const SectionMesh& S = *ids_.plane(s);
    const Eigen::Vector2d& p = S.points[g - ids_.base(s)];
    return {p.x(), p.y(), S.offset};
  }

  int addPoint(double u, double v, double w) {
    points_.emplace_back(u, v, w);
    return ids_.firstNew + static_cast<int>(points_.size()) - 1;
  }

  SlabVertices ids_;
  int branchingRounds_;
  std::vector<Eigen::Vector3d>& points_;
};

}  // namespace

DelaunaySlab delaunaySlab(const SectionMesh& A, const SectionMesh& B, int baseA, int baseB, int firstNewId,
                          int branchingRounds) {
  SlabVertices ids;
  ids.A = &A;
  ids.B = &B;
  ids.baseA = baseA;
  ids.baseB = baseB;
  ids.firstNew = firstNewId;
  std::vector<Eigen::Vector3d> points;
  DelaunaySlab slab = SlabBuilder(ids, branchingRounds, points).build();
  slab.points = std::move(points);
  return slab;
}

}  // namespace bf
