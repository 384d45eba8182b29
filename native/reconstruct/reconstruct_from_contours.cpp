// Delaunay reconstruction from serial contours (see reconstruct_from_contours.h
// for the method; Boissonnat 1988, Boissonnat & Geiger 1993, NUAGES).  The only
// translation unit with CGAL triangulations: they compile slowly.
//
// Coordinates inside: (u, v, offset) of the section frame, mm; the frame is
// orthonormal and right-handed, so orientation and volume carry over to world.
#include "reconstruct/reconstruct_from_contours.h"

#include "core/edge_key.h"
#include "core/parallel.h"
#include "core/union_find.h"
#include "reconstruct/prism_slab.h"
#include "reconstruct/slab_id_table.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iterator>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <mutex>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace bf {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = K::Point_2;
using Point3 = K::Point_3;

using Vb2 = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fb2 = CGAL::Triangulation_face_base_with_info_2<int, K>;
using Tds2 = CGAL::Triangulation_data_structure_2<Vb2, Fb2>;
using Dt2 = CGAL::Delaunay_triangulation_2<K, Tds2>;

using Vb3 = CGAL::Triangulation_vertex_base_with_info_3<int, K>;
using Cb3 = CGAL::Triangulation_cell_base_with_info_3<int, K, CGAL::Delaunay_triangulation_cell_base_3<K>>;
using Tds3 = CGAL::Triangulation_data_structure_3<Vb3, Cb3>;
using Dt3 = CGAL::Delaunay_triangulation_3<K, Tds3>;

// One section: its conforming Delaunay triangulation and the regions it bounds.
struct SectionMesh {
  double offset = 0.0;
  std::vector<Eigen::Vector2d> points;         // refined contour points, local ids
  std::vector<int> prevPoint, nextPoint;       // neighbours along the contour
  std::vector<std::vector<int>> contours;      // refined, local ids
  std::vector<std::vector<int>> inputPoint;    // per refined vertex: input index or -1
  std::unordered_set<std::uint64_t> contourEdges;
  std::unique_ptr<Dt2> dt;
  // Face info = region component; component 0 is the unbounded exterior.
  std::vector<char> componentInside;
  std::vector<std::array<int, 3>> inner;  // internal triangles, local ids
  int steiner = 0;

  std::vector<Dt2::Vertex_handle> handle;  // per local id
  bool empty() const { return points.empty(); }
  // `near`: a local id near (u, v) whose face starts the walk, or -1; a
  // walk from an arbitrary face crosses O(sqrt n) faces.
  Dt2::Face_handle locate(double u, double v, int near = -1) const {
    return near < 0 ? dt->locate(Point2(u, v)) : dt->locate(Point2(u, v), handle[near]->face());
  }
  int componentAt(double u, double v, int near = -1) const {
    if (empty()) return 0;
    auto f = locate(u, v, near);
    return dt->is_infinite(f) ? 0 : f->info();
  }
  bool inside(double u, double v, int near = -1) const {
    return componentInside[componentAt(u, v, near)] != 0;
  }
  // Distance to the contours, negative inside.  The nearest contour vertex's
  // two edges carry the nearest point unless the contours are far sparser
  // than their separation, which section spacing excludes; a heuristic only
  // decides tetrahedra that touch both planes in at most a vertex.
  double signedDistance(double u, double v, int near = -1) const {
    if (empty()) return 1e30;
    const Eigen::Vector2d p(u, v);
    const int i = near < 0 ? dt->nearest_vertex(Point2(u, v))->info()
                           : dt->nearest_vertex(Point2(u, v), handle[near]->face())->info();
    auto segment = [&](int a, int b) {
      const Eigen::Vector2d d = points[b] - points[a];
      const double len2 = d.squaredNorm();
      const double t = len2 > 0 ? std::clamp((p - points[a]).dot(d) / len2, 0.0, 1.0) : 0.0;
      return (points[a] + t * d - p).norm();
    };
    const double dist = std::min(segment(prevPoint[i], i), segment(i, nextPoint[i]));
    return inside(u, v, i) ? -dist : dist;
  }
};

Status buildSection(const Section& section, int index, SectionMesh& out) {
  out.offset = section.offset;
  out.dt = std::make_unique<Dt2>();
  std::vector<std::pair<Point2, int>> pts;
  for (const Contour& c : section.contours) {
    std::vector<int> ids, input;
    for (size_t i = 0; i < c.size(); ++i) {
      ids.push_back(static_cast<int>(out.points.size()));
      input.push_back(static_cast<int>(i));
      pts.emplace_back(Point2(c[i].x(), c[i].y()), static_cast<int>(out.points.size()));
      out.points.push_back(c[i]);
    }
    out.contours.push_back(std::move(ids));
    out.inputPoint.push_back(std::move(input));
  }
  const std::string where = "section " + std::to_string(index);
  if (out.points.empty()) {
    out.componentInside = {0};
    return Status::ok();
  }
  out.dt->insert(pts.begin(), pts.end());
  if (out.dt->number_of_vertices() != out.points.size())
    return Status::fail(where + ": two contour points coincide");
  std::vector<Dt2::Vertex_handle> handle(out.points.size());
  for (auto v = out.dt->finite_vertices_begin(); v != out.dt->finite_vertices_end(); ++v) handle[v->info()] = v;

  // Conforming: split a contour edge at its midpoint until it is a Delaunay
  // edge.  Inserting a midpoint can break an edge checked earlier, hence the
  // passes until none splits.  The 3D Delaunay triangulation of two sections
  // restricts to each section's 2D Delaunay triangulation, so this is what
  // makes every contour edge an edge of the tetrahedra.
  for (int pass = 0;; ++pass) {
    bool split = false;
    for (size_t c = 0; c < out.contours.size(); ++c) {
      std::vector<int> ids, input;
      const auto& cur = out.contours[c];
      const auto& curIn = out.inputPoint[c];
      for (size_t i = 0; i < cur.size(); ++i) {
        const int a = cur[i], b = cur[(i + 1) % cur.size()];
        ids.push_back(a);
        input.push_back(curIn[i]);
        if (out.dt->is_edge(handle[a], handle[b])) continue;
        const Eigen::Vector2d m = 0.5 * (out.points[a] + out.points[b]);
        if ((out.points[a] - out.points[b]).norm() < 1e-9)
          return Status::fail(where + ": contour " + std::to_string(c) +
                              ": cannot make the contour edges Delaunay (edge shorter than 1e-9 mm)");
        const int id = static_cast<int>(out.points.size());
        const size_t before = out.dt->number_of_vertices();
        auto vh = out.dt->insert(Point2(m.x(), m.y()), handle[a]->face());
        if (out.dt->number_of_vertices() == before)
          return Status::fail(where + ": contour " + std::to_string(c) + ": a contour edge midpoint hits a point");
        vh->info() = id;
        out.points.push_back(m);
        handle.push_back(vh);
        ids.push_back(id);
        input.push_back(-1);
        ++out.steiner;
        split = true;
      }
      out.contours[c] = std::move(ids);
      out.inputPoint[c] = std::move(input);
    }
    if (!split) break;
    if (pass > 200) return Status::fail(where + ": contour edges do not become Delaunay after 200 splitting passes");
  }
  out.handle = std::move(handle);
  out.prevPoint.assign(out.points.size(), 0);
  out.nextPoint.assign(out.points.size(), 0);
  for (const auto& c : out.contours)
    for (size_t i = 0; i < c.size(); ++i) {
      const int a = c[i], b = c[(i + 1) % c.size()];
      out.contourEdges.insert(edgeKey(a, b));
      out.nextPoint[a] = b;
      out.prevPoint[b] = a;
    }

  // Even-odd regions by flooding: crossing a contour edge flips inside/outside.
  // Exact (no point-in-polygon arithmetic): contour edges are triangulation edges.
  for (auto f = out.dt->all_faces_begin(); f != out.dt->all_faces_end(); ++f) f->info() = -1;
  std::vector<std::pair<Dt2::Face_handle, char>> seeds;
  std::vector<Dt2::Face_handle> queue;
  auto flood = [&](Dt2::Face_handle start, char insideFlag, bool unbounded) {
    const int comp = static_cast<int>(out.componentInside.size());
    out.componentInside.push_back(insideFlag);
    queue.clear();
    if (unbounded) {
      auto circ = out.dt->incident_faces(out.dt->infinite_vertex()), done = circ;
      do {
        circ->info() = comp;
        queue.push_back(circ);
      } while (++circ != done);
    } else {
      start->info() = comp;
      queue.push_back(start);
    }
    while (!queue.empty()) {
      auto f = queue.back();
      queue.pop_back();
      for (int i = 0; i < 3; ++i) {
        auto g = f->neighbor(i);
        auto va = f->vertex(Dt2::cw(i)), vb = f->vertex(Dt2::ccw(i));
        const bool contour = !out.dt->is_infinite(va) && !out.dt->is_infinite(vb) &&
                             out.contourEdges.count(edgeKey(va->info(), vb->info()));
        if (contour) {
          if (g->info() < 0) seeds.emplace_back(g, insideFlag ? 0 : 1);
          continue;
        }
        if (g->info() < 0) {
          g->info() = comp;
          queue.push_back(g);
        }
      }
    }
  };
  flood(Dt2::Face_handle(), 0, true);
  while (!seeds.empty()) {
    auto [f, flag] = seeds.back();
    seeds.pop_back();
    if (f->info() < 0) flood(f, flag, false);
  }
  for (auto f = out.dt->finite_faces_begin(); f != out.dt->finite_faces_end(); ++f) {
    if (!out.componentInside[f->info()]) continue;
    out.inner.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  }
  return Status::ok();
}

// Whether a slab's lateral surface (its faces off the section planes) is a
// union of planar pieces: every connected piece is a sphere with holes, the
// holes being the slab's contours, so that V - E + F = 2 - (its contours)
// for each.  A Delaunay slab that is not has a tunnel between its two
// planes, or a closed bubble, which the sections do not show.
template <class InPlane>
bool planarPatches(const std::vector<std::array<int, 3>>& faces, InPlane inPlane,
                   const std::vector<const std::vector<int>*>& contours, const std::vector<int>& contourBase) {
  std::vector<std::array<int, 3>> lateral;
  for (const auto& t : faces)
    if (!inPlane(t)) lateral.push_back(t);
  std::vector<int> ids;  // the lateral vertices, sorted: dense local numbers
  for (const auto& t : lateral) ids.insert(ids.end(), t.begin(), t.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  auto local = [&](int g) { return static_cast<int>(std::lower_bound(ids.begin(), ids.end(), g) - ids.begin()); };
  UnionFind pieces(static_cast<int>(ids.size()));
  std::vector<std::uint64_t> edges;
  for (const auto& t : lateral) {
    pieces.unite(local(t[0]), local(t[1]));
    pieces.unite(local(t[0]), local(t[2]));
    for (int i = 0; i < 3; ++i) edges.push_back(edgeKey(t[i], t[(i + 1) % 3]));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  const long chi = static_cast<long>(ids.size()) - static_cast<long>(edges.size()) + static_cast<long>(lateral.size());
  std::vector<long> holes(ids.size(), 0);  // per piece (its root): the contours on it
  for (size_t c = 0; c < contours.size(); ++c) {
    const int g = contourBase[c] + contours[c]->front();
    if (std::binary_search(ids.begin(), ids.end(), g)) ++holes[pieces.find(local(g))];
  }
  long planar = 0;
  for (size_t v = 0; v < ids.size(); ++v) {
    if (pieces.find(static_cast<int>(v)) != static_cast<int>(v)) continue;
    if (holes[v] == 0) return false;  // a closed piece inside the slab
    planar += 2 - holes[v];
  }
  return chi == planar;
}

enum class Part { None, Contour, Internal, External };

struct SlabOutput {
  std::vector<std::array<int, 3>> faces;
  std::vector<std::array<int, 4>> tets;
  int internal = 0, skeleton = 0, conflicts = 0, repaired = 0;
  bool prism = false;  // the Delaunay slab was replaced by mid-height prisms
};

// Cell info bits: kept in the solid; decided by a heuristic rule (may be
// toggled by the repair), as opposed to forced by a section's inside/outside.
constexpr int kKept = 1, kSoft = 2;

class Reconstructor {
 public:
  Reconstructor(const ContourStack& stack, const ReconstructionOptions& options) : stack_(stack), options_(options) {}

  Result<ContourReconstruction> run(const Progress& progress) {
    const int n = static_cast<int>(stack_.sections.size());
    ContourReconstruction result;
    auto lap = [&result, t = std::chrono::steady_clock::now()](const char* phase) mutable {
      const auto now = std::chrono::steady_clock::now();
      result.phaseSeconds.emplace_back(phase, std::chrono::duration<double>(now - t).count());
      t = now;
    };
    if (n < 2) return Result<ContourReconstruction>::fail("the stack has fewer than 2 sections: nothing to reconstruct");
    sections_.resize(n);
    base_.resize(n);
    for (int k = 0; k < n; ++k) {
      if (auto s = buildSection(stack_.sections[k], k, sections_[k]); !s) return Result<ContourReconstruction>::failFrom(s);
      base_[k] = static_cast<int>(position_.size());
      for (const auto& p : sections_[k].points) {
        position_.emplace_back(p.x(), p.y(), sections_[k].offset);
        section_.push_back(k);
      }
      progress.report("section triangulations", (k + 1.0) / n);
    }
    lap("sections");
    // The slabs are independent but for the ids of their mid-height points:
    // each is built on whichever thread takes it next, numbering its own
    // points (slab_id_table.h), and they are joined in slab order, with those
    // ids moved to where a sequential run would have put them.
    const int slabs = n - 1, sharedIds = static_cast<int>(position_.size());
    std::vector<SlabOutput> outputs(slabs);
    std::vector<std::vector<Eigen::Vector3d>> ownPosition(slabs);
    std::vector<std::vector<int>> ownSection(slabs);
    std::mutex reporting;
    int built = 0;
    parallelForDynamic(slabs, [&](size_t k) {
      SlabIdTable<Eigen::Vector3d>::Binding positions(position_, ownPosition[k]);
      SlabIdTable<int>::Binding sections(section_, ownSection[k]);
      outputs[k] = reconstructSlab(static_cast<int>(k));
      std::lock_guard<std::mutex> lock(reporting);
      progress.report("slab tetrahedra", static_cast<double>(++built) / slabs);
    });
    for (int k = 0; k < slabs; ++k) {
      SlabOutput& slab = outputs[k];
      const int shift = static_cast<int>(position_.size()) - sharedIds;
      for (auto& f : slab.faces)
        for (int& g : f)
          if (g >= sharedIds) g += shift;
      for (auto& t : slab.tets)
        for (int& g : t)
          if (g >= sharedIds) g += shift;
      position_.shared().insert(position_.shared().end(), ownPosition[k].begin(), ownPosition[k].end());
      section_.shared().insert(section_.shared().end(), ownSection[k].begin(), ownSection[k].end());
      std::vector<Eigen::Vector3d>().swap(ownPosition[k]);
      std::vector<int>().swap(ownSection[k]);
      result.internalPoints += slab.internal;
      result.skeletonPoints += slab.skeleton;
      result.unresolvedConflicts += slab.conflicts;
      result.repairedCells += slab.repaired;
      result.prismSlabs += slab.prism ? 1 : 0;
    }
    for (const auto& s : sections_) result.steinerPoints += s.steiner;
    lap("slabs");
    drops_.assign(slabs, {});
    if (options_.cutTunnels) {
      cutTunnels(outputs, progress, result.tunnelCuts);
      lap("tunnel_cuts");
      closeComplementLoops(outputs, progress, result.complementLoopSlabs, result.islandSlabs);
      lap("complement_loops");
    }
    if (options_.openCavities) {
      cutSulcalChannels(outputs, progress, result.sulcalChannels, result.bridges);
      lap("sulcal_channels");
    }
    result.prismSlabs += converted_;
    std::vector<std::array<int, 3>> faces;
    size_t faceCount = 0, tetCount = 0;
    for (const auto& slab : outputs) faceCount += slab.faces.size(), tetCount += slab.tets.size();
    faces.reserve(faceCount);
    for (auto& slab : outputs) {
      faces.insert(faces.end(), slab.faces.begin(), slab.faces.end());
      std::vector<std::array<int, 3>>().swap(slab.faces);
    }
    const std::vector<char> drop = cancelledFaces(faces);

    // Compact: surface vertices, then solid vertices.
    std::vector<int> surfaceIndex(position_.size(), -1), solidIndex(position_.size(), -1);
    auto world = [&](int g) {
      const Eigen::Vector3d& p = position_[g];
      return stack_.toWorld(p.z(), Eigen::Vector2d(p.x(), p.y()));
    };
    for (size_t f = 0; f < faces.size(); ++f) {
      if (drop[f]) continue;
      std::array<int, 3> tri;
      for (int c = 0; c < 3; ++c) {
        const int g = faces[f][c];
        if (surfaceIndex[g] < 0) {
          surfaceIndex[g] = static_cast<int>(result.surface.vertices.size());
          result.surface.vertices.push_back(world(g));
          result.vertexSection.push_back(section_[g]);
        }
        tri[c] = surfaceIndex[g];
      }
      result.surface.triangles.push_back(tri);
    }
    // Slab by slab, each freed once copied: the tetrahedra are the largest
    // arrays here (17 M on Colin27's pial).
    result.solid.tetrahedra.reserve(tetCount);
    for (auto& slab : outputs) {
      for (const auto& t : slab.tets) {
        std::array<int, 4> q;
        for (int c = 0; c < 4; ++c) {
          const int g = t[c];
          if (solidIndex[g] < 0) {
            solidIndex[g] = static_cast<int>(result.solid.vertices.size());
            result.solid.vertices.push_back(world(g));
          }
          q[c] = solidIndex[g];
        }
        result.solid.tetrahedra.push_back(q);
      }
      slab = SlabOutput{};
    }
    result.contourVertices.resize(n);
    result.contourInputPoint.resize(n);
    for (int k = 0; k < n; ++k) {
      for (size_t c = 0; c < sections_[k].contours.size(); ++c) {
        std::vector<int> ids;
        for (int local : sections_[k].contours[c]) ids.push_back(surfaceIndex[base_[k] + local]);
        result.contourVertices[k].push_back(std::move(ids));
        result.contourInputPoint[k].push_back(sections_[k].inputPoint[c]);
      }
    }
    lap("assembly");
    return result;
  }

 private:
  struct TripleHash {
    size_t operator()(const std::array<int, 3>& t) const {
      return (static_cast<size_t>(t[0]) * 73856093u) ^ (static_cast<size_t>(t[1]) * 19349663u) ^
             (static_cast<size_t>(t[2]) * 83492791u);
    }
  };

  // Inner section planes are shared by the slabs on both sides: a kept
  // internal triangle appears once from below and once from above, and cancels.
  std::vector<char> cancelledFaces(const std::vector<std::array<int, 3>>& faces) const {
    std::unordered_map<std::array<int, 3>, int, TripleHash> seen;
    std::vector<char> drop(faces.size(), 0);
    for (size_t f = 0; f < faces.size(); ++f) {
      auto key = faces[f];
      if (section_[key[0]] < 0 || section_[key[0]] != section_[key[1]] || section_[key[0]] != section_[key[2]]) continue;
      std::sort(key.begin(), key.end());
      auto [it, fresh] = seen.emplace(key, static_cast<int>(f));
      if (!fresh && !drop[it->second]) {
        drop[it->second] = 1;
        drop[f] = 1;
      }
    }
    return drop;
  }

  // Sulcal channels and bridges (prism_slab.h): the surface components
  // enclosing negative volume are cavities, those enclosing positive volume
  // but the largest islands; channels reopen the first, bridges join the
  // second.  Cavities are pieces of the complement the slabs cut off
  // (a thin oblique sulcus whose cross-sections do not overlap).  Each prism
  // slab where a contour bounds a cavity is rebuilt with channels through its
  // overlap towards another piece of the complement, or bridges across the
  // gap to another piece of the solid; union-finds over the cavities (label
  // 0 is the outside) and the islands (0 is the main solid) keep either from
  // closing a loop, which would trade the cavity or island for a tunnel.
  void cutSulcalChannels(std::vector<SlabOutput>& slabs, const Progress& progress, int& channelsCut,
                         int& bridgesAdded) {
    const int n = static_cast<int>(sections_.size());
    std::vector<std::array<int, 3>> faces;
    for (const auto& slab : slabs) faces.insert(faces.end(), slab.faces.begin(), slab.faces.end());
    const std::vector<char> drop = cancelledFaces(faces);
    UnionFind components(static_cast<int>(position_.size()));
    for (size_t f = 0; f < faces.size(); ++f) {
      if (drop[f]) continue;
      components.unite(faces[f][0], faces[f][1]);
      components.unite(faces[f][0], faces[f][2]);
    }
    // Each component is named by its smallest vertex id, not by the union-find's root: the labels below
    // are numbered in that order, and the candidates' ties are broken by label.
    std::vector<int> smallest(position_.size(), -1);
    for (int v = 0; v < static_cast<int>(position_.size()); ++v) {
      int& s = smallest[components.find(v)];
      if (s < 0) s = v;
    }
    auto find = [&](int v) { return smallest[components.find(v)]; };
    std::unordered_map<int, double> volume;  // per component root, in (u, v, w): the frame is orthonormal
    for (size_t f = 0; f < faces.size(); ++f) {
      if (drop[f]) continue;
      const auto& t = faces[f];
      volume[find(t[0])] += position_[t[0]].dot(position_[t[1]].cross(position_[t[2]])) / 6.0;
    }
    // Cavities (negative volume) label the complement, islands (positive,
    // all but the largest) the solid; label 0 is the outside, the main solid.
    std::unordered_map<int, int> cavity, island;  // component root -> label 1, 2, ...
    int mainRoot = -1;
    for (const auto& [r, v] : volume)
      if (v > 0 && (mainRoot < 0 || v > volume.at(mainRoot) || (v == volume.at(mainRoot) && r < mainRoot))) mainRoot = r;
    for (const auto& [r, v] : volume) {
      if (v < 0) cavity.emplace(r, 0);
      if (v > 0 && r != mainRoot) island.emplace(r, 0);
    }
    if (cavity.empty() && island.empty()) return;
    for (auto* labels : {&cavity, &island}) {
      std::vector<int> roots;
      for (const auto& [r, label] : *labels) roots.push_back(r);
      std::sort(roots.begin(), roots.end());
      for (size_t i = 0; i < roots.size(); ++i) (*labels)[roots[i]] = static_cast<int>(i) + 1;
    }
    // The label outside each contour edge, in prismSection's edge order.
    std::vector<std::vector<int>> edgeLabel(n), solidLabel(n);
    for (int k = 0; k < n; ++k)
      for (const auto& c : sections_[k].contours) {
        const int r = find(base_[k] + c.front());
        const auto it = cavity.find(r), is = island.find(r);
        edgeLabel[k].insert(edgeLabel[k].end(), c.size(), it == cavity.end() ? 0 : it->second);
        solidLabel[k].insert(solidLabel[k].end(), c.size(), is == island.end() ? 0 : is->second);
      }
    // 1. Candidates per slab at a cavity, on every core.  A Delaunay slab
    // takes part only where the prisms have its topology: the same lateral
    // pieces, joining the same contours.
    constexpr int kLocal = 1 << 30;  // a slab's own new points, renumbered when it is joined
    std::vector<int> wanted;
    for (int k = 0; k + 1 < n; ++k) {
      bool any = false;
      for (int j : {k, k + 1}) {
        for (int label : edgeLabel[j]) any = any || label != 0;
        for (int label : solidLabel[j]) any = any || label != 0;
      }
      if (any) wanted.push_back(k);
    }
    std::vector<std::vector<ChannelCandidate>> candidates(wanted.size());
    std::vector<PlainRefinementCounts> plainCounts(wanted.size());
    std::vector<char> convert(wanted.size(), 0);
    // The largest slabs first (the refinement's crossings grow with the
    // product of the sections' sizes), so that the threads finish together.
    std::vector<size_t> largestFirst(wanted.size());
    for (size_t i = 0; i < wanted.size(); ++i) largestFirst[i] = i;
    auto slabSize = [&](size_t i) {
      return static_cast<double>(sections_[wanted[i]].points.size()) * sections_[wanted[i] + 1].points.size();
    };
    std::stable_sort(largestFirst.begin(), largestFirst.end(),
                     [&](size_t a, size_t b) { return slabSize(a) > slabSize(b); });
    parallelForDynamic(wanted.size(), [&](size_t j) {
        const size_t i = largestFirst[j];
        const int k = wanted[i];
        ChannelRequest request;
        request.outsideLabel[0] = &edgeLabel[k];
        request.outsideLabel[1] = &edgeLabel[k + 1];
        request.insideLabel[0] = &solidLabel[k];
        request.insideLabel[1] = &solidLabel[k + 1];
        request.maxLength = options_.channelReach * std::abs(sections_[k + 1].offset - sections_[k].offset);
        // The plain prisms (for a Delaunay slab) from the refinement the candidates came from.
        auto plain = Result<PrismSlab>::fail("a prism slab already");
        candidates[i] = channelCandidates(prismSection(k), prismSection(k + 1), request, &drops_[k], &plainCounts[i],
                                          slabs[k].prism ? nullptr : &plain, kLocal);
        if (candidates[i].empty() || slabs[k].prism) return;
        if (plain && lateralSignature(plain->faces, k, kLocal) == lateralSignature(slabs[k].faces, k, kLocal))
          convert[i] = 1;
        else
          candidates[i].clear();
    });
    progress.report("sulcal channels", 0.3);

    // 2. Shortest first over the whole stack (Kruskal): a channel between
    // labels already joined would close a loop of the complement.
    // Bridges likewise over the solid's pieces, a loop of which is a tunnel.
    UnionFind complementJoined(static_cast<int>(cavity.size()) + 1), solidJoined(static_cast<int>(island.size()) + 1);
    struct Pick {
      double length;
      size_t slab, index;
    };
    std::vector<Pick> order;
    for (size_t i = 0; i < wanted.size(); ++i)
      for (size_t j = 0; j < candidates[i].size(); ++j) order.push_back({candidates[i][j].length, i, j});
    std::sort(order.begin(), order.end(), [](const Pick& a, const Pick& b) {
      return std::tie(a.length, a.slab, a.index) < std::tie(b.length, b.slab, b.index);
    });
    std::vector<std::vector<ChannelCandidate>> chosen(wanted.size());
    for (const Pick& p : order) {
      const ChannelCandidate& c = candidates[p.slab][p.index];
      if (!(c.bridge ? solidJoined : complementJoined).unite(c.labelX, c.labelY)) continue;
      chosen[p.slab].push_back(c);
    }

    // 3. The slabs with channels, rebuilt on every core, joined in slab order.
    std::vector<Result<PrismSlab>> rebuilt(wanted.size(), Result<PrismSlab>::fail("no channel"));
    parallelForDynamic(wanted.size(), [&](size_t j) {
      const size_t i = largestFirst[j];
      if (chosen[i].empty()) return;
      const int k = wanted[i];
      rebuilt[i] = prismSlab(prismSection(k), prismSection(k + 1), kLocal, &chosen[i], 0.05, &drops_[k],
                             &plainCounts[i]);
    });
    for (size_t i = 0; i < wanted.size(); ++i) {
      if (!rebuilt[i] || rebuilt[i]->channels + rebuilt[i]->bridges == 0) continue;  // the labels stay joined: a count, not a guarantee
      const int k = wanted[i];
      PrismSlab& prism = *rebuilt[i];
      install(slabs[k], prism, kLocal);
      if (convert[i]) ++converted_;
      channelsCut += prism.channels;
      bridgesAdded += prism.bridges;
    }
    progress.report("sulcal channels", 1.0);
  }

  // A prism slab built with its own new points numbered from `local` takes
  // the place of slab k's output, its points appended to the global ids.
  void install(SlabOutput& slab, PrismSlab& prism, int local) {
    const int base = static_cast<int>(position_.size());
    for (const auto& p : prism.newPoints) addMidPoint(p.x(), p.y(), p.z());
    for (auto& f : prism.faces)
      for (int& g : f)
        if (g >= local) g += base - local;
    for (auto& t : prism.tets)
      for (int& g : t)
        if (g >= local) g += base - local;
    slab.faces = std::move(prism.faces);
    slab.tets = std::move(prism.tets);
    slab.prism = true;
  }

  // Tunnel cuts (prism_slab.h, OverlapLink).  With cutTunnels the object has
  // genus 0, so a cycle of the graph whose nodes are the sections' regions
  // and whose links are the slabs' connections between them is a tunnel, and
  // one of its links is not in the object: a thin oblique sulcus that the
  // sections see as overlap.  Links are kept strongest first (largest
  // overlap area; a maximum spanning forest, Kruskal) and a link that would
  // close a cycle is dropped from its slab's middle layer.  A Delaunay
  // slab's connections are fixed unless the prisms join the same regions,
  // and, where a drop is wanted there, reproduce its lateral pieces exactly;
  // a Delaunay slab whose fixed connections close a cycle becomes prisms;
  // an overlap that is not a disk is fixed (dropping it would change the
  // complement).  Each drop lowers the genus by one: the regions it joined
  // stay joined through the forest.
  void cutTunnels(std::vector<SlabOutput>& slabs, const Progress& progress, int& cuts) {
    const int n = static_cast<int>(sections_.size());
    // Global region ids, per section per contour edge (prismSection's order).
    std::vector<std::vector<int>> edgeRegion(n);
    std::vector<int> regionBase(n + 1, 0);
    std::vector<std::vector<int>> firstEdge(n);  // per contour, its first edge
    for (int k = 0; k < n; ++k) {
      edgeRegion[k] = sectionRegions(prismSection(k));
      int count = 0;
      for (int& r : edgeRegion[k]) {
        count = std::max(count, r + 1);
        if (r >= 0) r += regionBase[k];
      }
      regionBase[k + 1] = regionBase[k] + count;
      int e = 0;
      for (const auto& c : sections_[k].contours) {
        firstEdge[k].push_back(e);
        e += static_cast<int>(c.size());
      }
    }
    auto contourRegion = [&](int k, size_t c) { return edgeRegion[k][firstEdge[k][c]]; };
    const int regions = regionBase[n];
    // Per slab: its overlap links, and for a Delaunay slab the regions its
    // solid pieces group (per region of the two sections, a representative).
    std::vector<std::vector<OverlapLink>> links(n - 1);
    std::vector<char> droppable(n - 1, 0);
    std::vector<std::vector<int>> signatures(n - 1);
    parallelForDynamic(n - 1, [&](size_t slab) {
        const int k = static_cast<int>(slab);
        links[k] = overlapLinks(prismSection(k), prismSection(k + 1), edgeRegion[k], edgeRegion[k + 1]);
        if (slabs[k].prism) {
          droppable[k] = 1;
          return;
        }
        // The Delaunay slab's grouping: regions joined through its lateral pieces.
        signatures[k] = lateralSignature(slabs[k].faces, k, static_cast<int>(position_.size()));
        const std::vector<int>& signature = signatures[k];
        if (signature.size() == 1 && signature[0] == -1) return;
        const int lo = regionBase[k], count = regionBase[k + 2] - lo;
        UnionFind delaunay(count), prism(count);
        std::vector<int> pieceRegion;
        size_t c = 0;
        for (int j : {k, k + 1})
          for (size_t i = 0; i < sections_[j].contours.size(); ++i, ++c) {
            const int piece = signature[c], r = contourRegion(j, i) - lo;
            if (piece >= static_cast<int>(pieceRegion.size())) pieceRegion.resize(piece + 1, -1);
            if (pieceRegion[piece] < 0)
              pieceRegion[piece] = r;
            else
              delaunay.unite(r, pieceRegion[piece]);
          }
        for (const auto& l : links[k]) prism.unite(l.regionA - lo, l.regionB - lo);
        bool same = true;
        for (int a = 0; a < count && same; ++a)
          for (int b = a + 1; b < count && same; ++b)
            same = (delaunay.find(a) == delaunay.find(b)) == (prism.find(a) == prism.find(b));
        droppable[k] = same ? 2 : 0;  // 2: a Delaunay slab the prisms may replace
    });
    progress.report("tunnel cuts", 0.3);

    struct Link {
      double area;
      int slab, index;
    };
    std::vector<Link> order;
    for (int k = 0; k + 1 < n; ++k)
      for (size_t i = 0; i < links[k].size(); ++i) order.push_back({links[k][i].area, k, static_cast<int>(i)});
    std::sort(order.begin(), order.end(), [](const Link& a, const Link& b) {
      return std::tie(b.area, a.slab, a.index) < std::tie(a.area, b.slab, b.index);
    });
    // Kruskal, again whenever a Delaunay slab turns out not to be replaceable.
    std::vector<std::vector<Eigen::Vector2d>> drops;
    std::vector<char> forced(n - 1, 0);  // Delaunay slabs replaced by prisms: their joins closed a cycle
    for (;;) {
      bool again = false;
      for (int k = 0; k + 1 < n; ++k)
        if (forced[k]) droppable[k] = 4;
      UnionFind joined(regions);
      auto join = [&](int a, int b) { joined.unite(a, b); };
      for (int k = 0; k + 1 < n; ++k) {
        if (droppable[k]) {
          for (const auto& l : links[k])
            if (!l.disk) join(l.regionA, l.regionB);
          continue;
        }
        // Fixed: the Delaunay slab's own grouping.
        const std::vector<int>& signature = signatures[k];
        std::vector<int> pieceRegion;
        size_t c = 0;
        for (int j : {k, k + 1})
          for (size_t i = 0; i < sections_[j].contours.size() && signature.size() > 1; ++i, ++c) {
            const int piece = signature[c], r = contourRegion(j, i);
            if (piece >= static_cast<int>(pieceRegion.size())) pieceRegion.resize(piece + 1, -1);
            if (pieceRegion[piece] < 0)
              pieceRegion[piece] = r;
            else if (r != pieceRegion[piece]) {
              // A cycle of fixed joins: this slab becomes prisms, whose joins may be cut.
              if (joined.find(r) == joined.find(pieceRegion[piece]) && !forced[k]) {
                forced[k] = 1;
                again = true;
              }
              join(r, pieceRegion[piece]);
            }
          }
      }
      drops.assign(n - 1, {});
      for (const Link& o : order) {
        const OverlapLink& l = links[o.slab][o.index];
        if (!droppable[o.slab] || !l.disk) continue;
        if (!joined.unite(l.regionA, l.regionB)) drops[o.slab].push_back(l.inside);
      }
      if (again) continue;
      // A Delaunay slab with drops: the plain prisms must have its lateral pieces.
      for (int k = 0; k + 1 < n; ++k) {
        if (droppable[k] != 2 || drops[k].empty()) continue;
        constexpr int kLocal = 1 << 30;
        auto plain = prismSlab(prismSection(k), prismSection(k + 1), kLocal);
        if (plain && lateralSignature(plain->faces, k, kLocal) == lateralSignature(slabs[k].faces, k, kLocal)) {
          droppable[k] = 3;  // checked
        } else {
          droppable[k] = 0;
          again = true;
        }
      }
      if (!again) break;
    }
    progress.report("tunnel cuts", 0.6);

    // The slabs with drops, rebuilt on every core, joined in slab order.
    constexpr int kLocal = 1 << 30;
    std::vector<int> wanted;
    for (int k = 0; k + 1 < n; ++k)
      if (!drops[k].empty() || forced[k]) wanted.push_back(k);
    std::vector<Result<PrismSlab>> rebuilt(wanted.size(), Result<PrismSlab>::fail("no cut"));
    parallelForDynamic(wanted.size(), [&](size_t i) {
      const int k = wanted[i];
      rebuilt[i] = prismSlab(prismSection(k), prismSection(k + 1), kLocal, nullptr, 0.05, &drops[k]);
    });
    for (size_t i = 0; i < wanted.size(); ++i) {
      const int k = wanted[i];
      if (!rebuilt[i] || (rebuilt[i]->cuts == 0 && !forced[k])) continue;  // the checks failed: the slab keeps its links
      if (!slabs[k].prism) ++converted_;
      install(slabs[k], *rebuilt[i], kLocal);
      drops_[k] = std::move(drops[k]);
      cuts += rebuilt[i]->cuts;
    }
    progress.report("tunnel cuts", 1.0);
  }

  // Loops of the complement (the dual of the tunnel cuts).  A closed surface
  // has as many tunnels through its inside as around it, so a genus-0 object
  // also leaves the graph of the complement's pieces acyclic: nodes are the
  // complement's regions of each section (the unbounded one and each hole),
  // and each slab's complement pieces join the regions they touch.  A
  // Delaunay slab can join a section's hole to a neighbouring gap the next
  // section does not have there (a hole that ends as a pit, whose column the
  // tetrahedra open sideways into a nearby sulcus); when that closes a cycle
  // with the other slabs' joins, the slab becomes prisms, which join holes
  // only through their overlap, provided the prisms group the solid's regions
  // the same way (the tunnel cuts' forest stands) and the cycle rank of the
  // complement graph falls without a component more (no new cavity).
  void closeComplementLoops(std::vector<SlabOutput>& slabs, const Progress& progress, int& replaced,
                            int& islandsJoined) {
    const int n = static_cast<int>(sections_.size());
    // Per section, per contour: the plane region (face component) inside and outside it.
    std::vector<int> regionBase(n + 1, 0);
    std::vector<std::vector<int>> insideOf(n), outsideOf(n);
    for (int k = 0; k < n; ++k) {
      const SectionMesh& S = sections_[k];
      regionBase[k + 1] = regionBase[k] + static_cast<int>(S.componentInside.size());
      if (S.empty()) continue;
      std::unordered_map<std::uint64_t, std::pair<int, int>> side;  // contour edge -> (inside, outside)
      for (auto f = S.dt->all_faces_begin(); f != S.dt->all_faces_end(); ++f)
        for (int i = 0; i < 3; ++i) {
          auto va = f->vertex(Dt2::cw(i)), vb = f->vertex(Dt2::ccw(i));
          if (S.dt->is_infinite(va) || S.dt->is_infinite(vb)) continue;
          const std::uint64_t e = edgeKey(va->info(), vb->info());
          if (!S.contourEdges.count(e)) continue;
          const int comp = S.dt->is_infinite(f) ? 0 : f->info();
          auto& s = side.emplace(e, std::make_pair(-1, -1)).first->second;
          (S.componentInside[comp] ? s.first : s.second) = regionBase[k] + comp;
        }
      for (const auto& c : S.contours) {
        const auto it = side.find(edgeKey(c[0], c[1]));
        // Contour edges are edges of the conforming triangulation (buildSection): never otherwise.
        if (it == side.end() || it->second.first < 0 || it->second.second < 0) return;
        insideOf[k].push_back(it->second.first);
        outsideOf[k].push_back(it->second.second);
      }
    }
    const int below = regionBase[n], above = below + 1, nodes = above + 1;
    // A slab's joins, from its lateral pieces: per piece, the regions on
    // either side of the contours it bounds.  Empty for a slab with a closed
    // piece (its checks failed; the guarantees will say so).
    struct Joins {
      std::vector<std::pair<int, int>> solid, complement;
    };
    auto joinsOf = [&](const std::vector<std::array<int, 3>>& faces, int k, int firstNew) {
      Joins j;
      const std::vector<int> signature = lateralSignature(faces, k, firstNew);
      if (signature.size() == 1 && signature[0] == -1) return j;
      // The slab's pieces on each side join the regions their lateral pieces
      // meet (several lateral pieces can bound one slab piece: its outline
      // and the walls of its holes); a local union-find keeps one join per
      // region a piece adds, so that only cycles between slabs are counted.
      const int lo = regionBase[k], count = regionBase[k + 2] - lo;
      auto local = [&](int region) { return region == below ? count : region == above ? count + 1 : region - lo; };
      auto global = [&](int i) { return i == count ? below : i == count + 1 ? above : lo + i; };
      UnionFind solidJoined(count + 2), complementJoined(count + 2);
      std::vector<int> solidOf, complementOf;
      size_t c = 0;
      for (int s : {k, k + 1})
        for (size_t i = 0; i < sections_[s].contours.size(); ++i, ++c) {
          const int piece = signature[c];
          if (piece >= static_cast<int>(solidOf.size())) {
            solidOf.resize(piece + 1, -1);
            complementOf.resize(piece + 1, -1);
          }
          // The end sections' complement regions open onto the half-spaces beyond.
          const int in = local(insideOf[s][i]), out = local(s == 0 ? below : s == n - 1 ? above : outsideOf[s][i]);
          if (solidOf[piece] < 0) {
            solidOf[piece] = in;
            complementOf[piece] = out;
            continue;
          }
          if (solidJoined.unite(in, solidOf[piece])) j.solid.emplace_back(global(in), global(solidOf[piece]));
          if (complementJoined.unite(out, complementOf[piece]))
            j.complement.emplace_back(global(out), global(complementOf[piece]));
        }
      return j;
    };
    std::vector<Joins> joins(n - 1);
    parallelForDynamic(n - 1, [&](size_t k) {
      joins[k] = joinsOf(slabs[k].faces, static_cast<int>(k), static_cast<int>(position_.size()));
    });
    // Components and cycle rank of the complement's (or the solid's) graph.
    auto graph = [&](const std::vector<Joins>& all, bool solid = false) {
      UnionFind joined(nodes);
      long long rank = 0;
      int components = nodes;
      for (const auto& j : all)
        for (const auto& [a, b] : solid ? j.solid : j.complement) {
          if (joined.unite(a, b))
            --components;
          else
            ++rank;
        }
      return std::make_pair(components, rank);
    };
    auto [components, rank] = graph(joins);
    // Same partition of the two sections' solid regions?
    auto sameSolid = [&](int k, const Joins& x, const Joins& y) {
      const int lo = regionBase[k], count = regionBase[k + 2] - lo;
      UnionFind ux(count), uy(count);
      for (const auto& [a, b] : x.solid) ux.unite(a - lo, b - lo);
      for (const auto& [a, b] : y.solid) uy.unite(a - lo, b - lo);
      std::vector<int> toY(count, -1), toX(count, -1);  // a bijection between the classes
      for (int i = 0; i < count; ++i) {
        const int rx = ux.find(i), ry = uy.find(i);
        if (toY[rx] < 0 && toX[ry] < 0) {
          toY[rx] = ry;
          toX[ry] = rx;
        } else if (toY[rx] != ry || toX[ry] != rx) {
          return false;
        }
      }
      return true;
    };
    // The Delaunay slabs whose joins close a cycle after every prism slab's
    // and the Delaunay slabs' before them.
    UnionFind joinedBefore(nodes);
    std::vector<int> suspects;
    for (int pass : {0, 1})
      for (int k = 0; k + 1 < n; ++k) {
        if (slabs[k].prism != (pass == 0)) continue;
        bool closes = false;
        for (const auto& [a, b] : joins[k].complement)
          if (!joinedBefore.unite(a, b)) closes = true;
        if (closes && pass == 1) suspects.push_back(k);
      }
    constexpr int kLocal = 1 << 30;
    for (size_t i = 0; i < suspects.size(); ++i) {
      const int k = suspects[i];
      auto prism = prismSlab(prismSection(k), prismSection(k + 1), kLocal);
      if (!prism) continue;
      Joins candidate = joinsOf(prism->faces, k, kLocal);
      if (!sameSolid(k, joins[k], candidate)) continue;
      std::swap(joins[k], candidate);
      const auto [c, r] = graph(joins);
      if (r < rank && c <= components) {
        install(slabs[k], *prism, kLocal);
        ++converted_;
        ++replaced;
        rank = r;
        components = c;
      } else {
        std::swap(joins[k], candidate);
      }
      progress.report("complement loops", (i + 1.0) / suspects.size());
    }

    // Islands: a piece of the solid the Delaunay slabs capped on both sides
    // (a blob in one section whose neighbours overlap it only slightly).
    // A Delaunay slab at a region outside the solid graph's largest
    // component becomes prisms where they join it through the overlap: the
    // solid's components fall, neither graph gains a cycle and the
    // complement's components stay.
    auto [solidComponents, solidRank] = graph(joins, true);
    UnionFind solidJoined(nodes);
    for (const auto& j : joins)
      for (const auto& [a, b] : j.solid) solidJoined.unite(a, b);
    // The main component has the most contours; of equal ones, the one with the smallest region.
    std::vector<int> size(nodes, 0), smallest(nodes, -1);
    for (int r = 0; r < nodes; ++r) {
      int& s = smallest[solidJoined.find(r)];
      if (s < 0) s = r;
    }
    for (int k = 0; k < n; ++k)
      for (int r : insideOf[k]) ++size[solidJoined.find(r)];
    int main = solidJoined.find(0);
    for (int r = 0; r < nodes; ++r)
      if (size[r] > size[main] || (size[r] == size[main] && size[r] > 0 && smallest[r] < smallest[main])) main = r;

    std::vector<int> islandSlabs;
    // Per contour edge, the region inside it (overlapLinks' labels).
    auto edgeRegions = [&](int s) {
      std::vector<int> labels;
      for (size_t i = 0; i < sections_[s].contours.size(); ++i)
        labels.insert(labels.end(), sections_[s].contours[i].size(), insideOf[s][i]);
      return labels;
    };
    for (int k = 0; k + 1 < n; ++k) {
      if (slabs[k].prism) continue;
      bool island = false;
      for (int s : {k, k + 1})
        for (int r : insideOf[s]) island = island || solidJoined.find(r) != main;
      if (!island) continue;
      // Only where the prisms would join two of the solid's components (the
      // overlap, from the contours' arrangement alone, is cheap).
      bool joins = false;
      for (const auto& l : overlapLinks(prismSection(k), prismSection(k + 1), edgeRegions(k), edgeRegions(k + 1)))
        joins = joins || solidJoined.find(l.regionA) != solidJoined.find(l.regionB);
      if (joins) islandSlabs.push_back(k);
    }
    for (const int k : islandSlabs) {
      auto prism = prismSlab(prismSection(k), prismSection(k + 1), kLocal);
      if (!prism) continue;
      Joins candidate = joinsOf(prism->faces, k, kLocal);
      std::swap(joins[k], candidate);
      const auto [c, r] = graph(joins);
      const auto [sc, sr] = graph(joins, true);
      if (sc < solidComponents && sr <= solidRank && c == components && r <= rank) {
        install(slabs[k], *prism, kLocal);
        ++converted_;
        ++islandsJoined;
        solidComponents = sc;
        solidRank = sr;
        rank = r;
      } else {
        std::swap(joins[k], candidate);
      }
    }
  }

  // The slab's lateral surface (faces off the section planes) as pieces:
  // per contour of sections k and k + 1 the piece it bounds (numbered by
  // first appearance), then each piece's Euler characteristic.  Ids from
  // firstNew on are the slab's own new points.
  std::vector<int> lateralSignature(const std::vector<std::array<int, 3>>& faces, int k, int firstNew) const {
    auto sectionOf = [&](int g) { return g < firstNew ? section_[g] : -1; };
    // Dense local numbering by sorting, not hashing: this runs on every
    // slab that the tunnel cuts and channels compare with its prisms.
    std::vector<std::array<int, 3>> lateral;
    for (const auto& t : faces) {
      const int s = sectionOf(t[0]);
      if (s >= 0 && s == sectionOf(t[1]) && s == sectionOf(t[2])) continue;
      lateral.push_back(t);
    }
    std::vector<int> ids;
    ids.reserve(3 * lateral.size());
    for (const auto& t : lateral) ids.insert(ids.end(), t.begin(), t.end());
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    auto local = [&](int g) {
      return static_cast<int>(std::lower_bound(ids.begin(), ids.end(), g) - ids.begin());
    };
    UnionFind pieceSets(static_cast<int>(ids.size()));
    auto find = [&](int x) { return pieceSets.find(x); };
    std::vector<std::array<int, 3>> dense(lateral.size());
    for (size_t f = 0; f < lateral.size(); ++f) {
      for (int i = 0; i < 3; ++i) dense[f][i] = local(lateral[f][i]);
      pieceSets.unite(dense[f][0], dense[f][1]);
      pieceSets.unite(dense[f][0], dense[f][2]);
    }
    // Pieces numbered by the first contour (in section order) they bound.
    std::vector<int> piece(ids.size(), -1), signature;
    int pieces = 0;
    for (int j : {k, k + 1})
      for (const auto& c : sections_[j].contours) {
        const int g = base_[j] + c.front();
        const auto at = std::lower_bound(ids.begin(), ids.end(), g);
        if (at == ids.end() || *at != g) {
          signature.push_back(pieces++);  // a contour with no lateral face: a piece of its own, without faces
          continue;
        }
        int& p = piece[find(static_cast<int>(at - ids.begin()))];
        if (p < 0) p = pieces++;
        signature.push_back(p);
      }
    // Euler characteristic per piece: V - E + F.
    std::vector<long long> chi(pieces, 0);
    std::vector<std::uint64_t> edges;
    edges.reserve(3 * dense.size());
    for (const auto& t : dense) {
      const int p = piece[find(t[0])];
      if (p < 0) return {-1};  // a closed piece bounding no contour: never the same topology
      chi[p] += 1;
      for (int i = 0; i < 3; ++i) edges.push_back(edgeKey(t[i], t[(i + 1) % 3]));
    }
    for (size_t v = 0; v < ids.size(); ++v) chi[piece[find(static_cast<int>(v))]] += 1;
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    for (std::uint64_t e : edges) chi[piece[find(edgeKeyFirst(e))]] -= 1;
    for (long long c : chi) signature.push_back(static_cast<int>(c));
    return signature;
  }

  int addMidPoint(double u, double v, double w) {
    position_.emplace_back(u, v, w);
    section_.push_back(-1);
    return static_cast<int>(position_.size()) - 1;
  }

  // Status of the face, edge or vertex a tetrahedron has in one section plane.
  Part partStatus(const SectionMesh& s, int k, const int* ids, int count) const {
    if (count < 2) return Part::None;
    if (count == 2) {
      if (s.contourEdges.count(edgeKey(ids[0] - base_[k], ids[1] - base_[k]))) return Part::Contour;
      const Eigen::Vector3d m = 0.5 * (position_[ids[0]] + position_[ids[1]]);
      return s.inside(m.x(), m.y(), ids[0] - base_[k]) ? Part::Internal : Part::External;
    }
    const Eigen::Vector3d c = (position_[ids[0]] + position_[ids[1]] + position_[ids[2]]) / 3.0;
    return s.inside(c.x(), c.y(), ids[0] - base_[k]) ? Part::Internal : Part::External;
  }

  // Regions of `self` meeting no region of the same kind in `other` (a
  // contour or hole that appears or vanishes): their internal Voronoi
  // skeleton goes to mid-height, so the region is capped between the planes
  // instead of coned down to a far contour vertex.
  void skeletonPoints(const SectionMesh& self, const SectionMesh& other, std::vector<char>& overlap,
                      std::vector<Eigen::Vector2d>& out) const {
    for (auto f = self.dt->finite_faces_begin(); f != self.dt->finite_faces_end(); ++f) {
      if (f->info() == 0 || overlap[f->info()]) continue;
      const Point2 cc = CGAL::circumcenter(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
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


  // Local validity of the slab's surface at vertex v: the boundary faces of
  // kept cells around v, leaving out faces in a section plane (they cancel
  // with the next slab or form the end caps).  Returns the number of defects:
  // an edge off the planes in other than 0 or 2 faces, a contour edge not in
  // exactly 1, another plane edge in any, and a link around v that is not one
  // path (v on a section: from one contour neighbour to the other) or one
  // cycle (v between the planes).  Zero everywhere makes the union of slabs
  // a closed 2-manifold: each section vertex's two half-links join at its
  // contour neighbours.
  int vertexDefects(const Dt3& dt, Dt3::Vertex_handle v, int k, std::vector<Dt3::Cell_handle>& cells) const {
    cells.clear();
    dt.finite_incident_cells(v, std::back_inserter(cells));
    const int gv = v->info();
    const int sv = section_[gv];
    // Small flat arrays, sorted, instead of hash maps: a vertex's star has a
    // few dozen faces, and this runs for every vertex of every slab.
    thread_local std::vector<std::pair<int, int>> edgeFaces;  // (other vertex, faces)
    thread_local std::vector<std::pair<int, int>> next;       // link: a -> b for face (v, a, b)
    thread_local std::vector<int> ends;
    edgeFaces.clear();
    next.clear();
    ends.clear();
    int defects = 0;
    for (auto c : cells) {
      if (!(c->info() & kKept)) continue;
      const int iv = c->index(v);
      for (int i = 0; i < 4; ++i) {
        if (i == iv) continue;
        auto nb = c->neighbor(i);
        if (!dt.is_infinite(nb) && (nb->info() & kKept)) continue;
        // The facet facing away from vertex i: finite cells are positively
        // oriented, and vertex_triple_index(i, .) sees vertex i on its positive side.
        int g[3] = {c->vertex(Dt3::vertex_triple_index(i, 0))->info(),
                    c->vertex(Dt3::vertex_triple_index(i, 2))->info(),
                    c->vertex(Dt3::vertex_triple_index(i, 1))->info()};
        if (section_[g[0]] >= 0 && section_[g[0]] == section_[g[1]] && section_[g[1]] == section_[g[2]]) continue;
        // Rotate so that v comes first: the link edge is (g[1], g[2]).
        while (g[0] != gv) std::rotate(g, g + 1, g + 3);
        ends.push_back(g[1]);
        ends.push_back(g[2]);
        next.emplace_back(g[1], g[2]);
      }
    }
    const SectionMesh* plane = sv == k ? &sections_[k] : sv == k + 1 ? &sections_[k + 1] : nullptr;
    std::sort(ends.begin(), ends.end());
    for (size_t i = 0; i < ends.size();) {
      size_t j = i;
      while (j < ends.size() && ends[j] == ends[i]) ++j;
      edgeFaces.emplace_back(ends[i], static_cast<int>(j - i));
      i = j;
    }
    // Contour edges at v must each carry one face even when no face touches v.
    if (plane) {
      const int local = gv - base_[sv];
      for (int w : {plane->prevPoint[local], plane->nextPoint[local]}) {
        const int gw = base_[sv] + w;
        auto at = std::lower_bound(edgeFaces.begin(), edgeFaces.end(), std::make_pair(gw, 0));
        if (at == edgeFaces.end() || at->first != gw) edgeFaces.insert(at, {gw, 0});
      }
    }
    for (const auto& [w, count] : edgeFaces) {
      const bool inPlane = plane && section_[w] == sv;
      if (!inPlane) {
        if (count != 0 && count != 2) ++defects;
      } else {
        const bool contour = plane->contourEdges.count(edgeKey(gv - base_[sv], w - base_[sv])) > 0;
        if (count != (contour ? 1 : 0)) ++defects;
      }
    }
    if (next.empty()) return defects;
    // A link vertex with two outgoing edges is a defect (the first one kept).
    std::stable_sort(next.begin(), next.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    size_t kept = 0;
    for (size_t i = 0; i < next.size(); ++i) {
      if (kept > 0 && next[kept - 1].first == next[i].first) {
        ++defects;
        continue;
      }
      next[kept++] = next[i];
    }
    next.resize(kept);
    // One path or one cycle.
    ends.clear();
    for (const auto& [a, b] : next) ends.push_back(b);
    std::sort(ends.begin(), ends.end());
    int start = -1, starts = 0;
    for (const auto& [a, b] : next)
      if (!std::binary_search(ends.begin(), ends.end(), a)) start = a, ++starts;
    if (plane ? starts != 1 : starts != 0) return defects + 1;
    if (start < 0) start = next.front().first;
    size_t steps = 0;
    for (int cur = start; steps <= next.size();) {
      auto it =
          std::lower_bound(next.begin(), next.end(), std::make_pair(cur, std::numeric_limits<int>::min()));
      if (it == next.end() || it->first != cur) break;
      cur = it->second;
      ++steps;
      if (cur == start) break;
    }
    return defects + (steps == next.size() ? 0 : 1);
  }

  // Non-solid connections (Boissonnat's "non-solid" tetrahedra joined to the
  // rest by an edge or a vertex) and other local defects: toggle the cells
  // decided by a heuristic rule around each defective vertex, keeping a
  // toggle when it lowers the defects of the vertices it touches.  Cells
  // forced by a section's inside/outside are never changed, so containment
  // is untouched.
  // `remaining` receives the vertices still defective.  Only the first pass
  // looks at every vertex; later ones at the defective and the touched.
  int repairSlab(Dt3& dt, int k, std::vector<Dt3::Vertex_handle>& remaining) {
    int toggled = 0;
    std::vector<Dt3::Cell_handle> cells, scratch, ring;
    std::vector<Dt3::Edge> edges;
    std::vector<Dt3::Vertex_handle> candidates, bad;
    std::unordered_set<Dt3::Vertex_handle> touched;
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) candidates.push_back(v);
    auto touch = [&](Dt3::Cell_handle c) {
      for (int q = 0; q < 4; ++q)
        if (!dt.is_infinite(c->vertex(q))) touched.insert(c->vertex(q));
    };
    for (int pass = 0;; ++pass) {
      bad.clear();
      for (auto v : candidates)
        if (vertexDefects(dt, v, k, scratch) > 0) bad.push_back(v);
      if (bad.empty() || pass == 8) break;
      touched.clear();
      bool changed = false;
      for (auto v : bad) {
        if (vertexDefects(dt, v, k, scratch) == 0) continue;
        cells.clear();
        dt.finite_incident_cells(v, std::back_inserter(cells));
        auto around = [&](Dt3::Cell_handle c) {
          int sum = 0;
          for (int i = 0; i < 4; ++i) sum += vertexDefects(dt, c->vertex(i), k, scratch);
          return sum;
        };
        for (auto c : cells) {
          if (!(c->info() & kSoft)) continue;
          const int before = around(c);
          if (before == 0) continue;
          c->info() ^= kKept;
          if (around(c) < before) {
            ++toggled;
            changed = true;
            touch(c);
          } else {
            c->info() ^= kKept;
          }
        }
        if (vertexDefects(dt, v, k, scratch) == 0) continue;
        // Two sheets meeting along an edge: around the edge the cells run
        // kept / removed / kept / removed; flipping one whole run (a wedge of
        // several cells) joins them, which no single flip does.
        edges.clear();
        dt.finite_incident_edges(v, std::back_inserter(edges));
        for (const auto& e : edges) {
          auto circ = dt.incident_cells(e), done = circ;
          ring.clear();
          do ring.push_back(circ); while (++circ != done);
          const size_t n = ring.size();
          auto kept = [&](size_t i) { return !dt.is_infinite(ring[i % n]) && (ring[i % n]->info() & kKept); };
          size_t first = 0;
          while (first < n && kept(first) == kept(first + n - 1)) ++first;
          if (first == n) continue;  // all one state: nothing to join
          for (size_t i = first; i < first + n;) {
            size_t j = i;
            while (j < first + n && kept(j) == kept(i)) ++j;
            bool soft = true;
            for (size_t m = i; m < j; ++m)
              if (dt.is_infinite(ring[m % n]) || !(ring[m % n]->info() & kSoft)) soft = false;
            if (soft) {
              std::unordered_set<Dt3::Vertex_handle> touched;
              for (size_t m = i; m < j; ++m)
                for (int q = 0; q < 4; ++q) touched.insert(ring[m % n]->vertex(q));
              auto sum = [&]() {
                int total = 0;
                for (auto w : touched) total += vertexDefects(dt, w, k, scratch);
                return total;
              };
              const int before = sum();
              for (size_t m = i; m < j; ++m) ring[m % n]->info() ^= kKept;
              if (sum() < before) {
                toggled += static_cast<int>(j - i);
                changed = true;
                for (size_t m = i; m < j; ++m) touch(ring[m % n]);
                break;  // the ring changed: the next edge
              }
              for (size_t m = i; m < j; ++m) ring[m % n]->info() ^= kKept;
            }
            i = j;
          }
        }
      }
      if (!changed) break;
      candidates = bad;
      for (auto v : touched) candidates.push_back(v);
      // By id, not by handle address: the order decides which flips win.
      std::sort(candidates.begin(), candidates.end(),
                [](Dt3::Vertex_handle a, Dt3::Vertex_handle b) { return a->info() < b->info(); });
      candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    }
    remaining = bad;
    return toggled;
  }

  // Saddles and ears the greedy flips cannot open: each flip alone makes
  // things worse, only several together help.  Around a vertex still
  // defective, remove connected groups (face-adjacent, up to kMaxGroup) of its
  // kept heuristic cells together, keeping a group removal when it lowers the defects
  // of the vertices those cells touch (a cell's state changes the defects of
  // its four vertices only, so the comparison is exact and every kept flip
  // strictly lowers the total: it terminates).  Forced cells stay as they are.
  int repairClusters(Dt3& dt, int k, std::vector<Dt3::Vertex_handle>& remaining) {
    constexpr size_t kMaxGroup = 8;
    int toggled = 0;
    // By id: the order of the vertices decides which flips win.
    std::sort(remaining.begin(), remaining.end(),
              [](Dt3::Vertex_handle a, Dt3::Vertex_handle b) { return a->info() < b->info(); });
    std::vector<Dt3::Cell_handle> cells, soft, scratch;
    std::vector<Dt3::Vertex_handle> still, around;
    for (auto v : remaining) {
      for (int iteration = 0; iteration < 16 && vertexDefects(dt, v, k, scratch) > 0; ++iteration) {
        cells.clear();
        dt.finite_incident_cells(v, std::back_inserter(cells));
        soft.clear();
        for (auto c : cells)
          if (c->info() & kSoft) soft.push_back(c);
        std::unordered_map<Dt3::Cell_handle, int> index;
        for (size_t i = 0; i < soft.size(); ++i) index.emplace(soft[i], static_cast<int>(i));
        std::vector<std::vector<int>> adjacent(soft.size());
        for (size_t i = 0; i < soft.size(); ++i)
          for (int f = 0; f < 4; ++f)
            if (auto it = index.find(soft[i]->neighbor(f)); it != index.end()) adjacent[i].push_back(it->second);
        // Connected groups, each once (sorted index lists).
        std::set<std::vector<int>> groups;
        std::vector<std::vector<int>> frontier;
        for (size_t i = 0; i < soft.size(); ++i) frontier.push_back({static_cast<int>(i)});
        for (size_t size = 1; size <= kMaxGroup && !frontier.empty(); ++size) {
          std::vector<std::vector<int>> grown;
          for (const auto& g : frontier) {
            if (!groups.insert(g).second) continue;
            if (size == kMaxGroup) continue;
            for (int i : g)
              for (int j : adjacent[i]) {
                if (std::find(g.begin(), g.end(), j) != g.end()) continue;
                auto h = g;
                h.insert(std::lower_bound(h.begin(), h.end(), j), j);
                if (!groups.count(h)) grown.push_back(std::move(h));
              }
          }
          frontier = std::move(grown);
        }
        bool improved = false;
        for (const auto& g : groups) {
          around.clear();
          for (int i : g)
            for (int q = 0; q < 4; ++q)
              if (!dt.is_infinite(soft[i]->vertex(q))) around.push_back(soft[i]->vertex(q));
          std::sort(around.begin(), around.end());
          around.erase(std::unique(around.begin(), around.end()), around.end());
          auto sum = [&]() {
            int total = 0;
            for (auto w : around) total += vertexDefects(dt, w, k, scratch);
            return total;
          };
          // Only removals: adding cells here can bridge two objects (the
          // fewest defects do not see components), removing cannot.
          bool allKept = true;
          for (int i : g)
            if (!(soft[i]->info() & kKept)) allKept = false;
          if (!allKept) continue;
          const int before = sum();
          for (int i : g) soft[i]->info() ^= kKept;
          if (sum() < before) {
            toggled += static_cast<int>(g.size());
            improved = true;
            break;
          }
          for (int i : g) soft[i]->info() ^= kKept;
        }
        if (!improved) break;
      }
      if (vertexDefects(dt, v, k, scratch) > 0) still.push_back(v);
    }
    remaining = still;
    return toggled;
  }

  SlabOutput reconstructSlab(int k) {
    SlabOutput out;
    const SectionMesh& A = sections_[k];
    const SectionMesh& B = sections_[k + 1];
    const double zA = A.offset, zB = B.offset, zm = 0.5 * (zA + zB);
    if (A.empty() && B.empty()) return out;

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
      pts.emplace_back(Point3(A.points[i].x(), A.points[i].y(), zA), base_[k] + static_cast<int>(i));
    for (size_t i = 0; i < B.points.size(); ++i)
      pts.emplace_back(Point3(B.points[i].x(), B.points[i].y(), zB), base_[k + 1] + static_cast<int>(i));
    for (const auto& s : skeleton) pts.emplace_back(Point3(s.x(), s.y(), zm), addMidPoint(s.x(), s.y(), zm));
    out.skeleton = static_cast<int>(skeleton.size());
    out.internal = out.skeleton;

    Dt3 dt;
    dt.insert(pts.begin(), pts.end());
    if (dt.dimension() < 3) return out;
    // A midpoint that landed on an existing point is not a vertex: its id stays unused.

    auto role = [&](int g) { return section_[g] == k ? 0 : section_[g] == k + 1 ? 1 : 2; };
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
          centroid += 0.25 * position_[g];
          const int r = role(g);
          if (r == 0) onA[na++] = g;
          if (r == 1) onB[nb++] = g;
        }
        const Part sA = partStatus(A, k, onA, na), sB = partStatus(B, k + 1, onB, nb);
        // A vertex of the cell in each plane starts the point locations there.
        const int nearA = na > 0 ? onA[0] - base_[k] : -1, nearB = nb > 0 ? onB[0] - base_[k + 1] : -1;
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
      out.repaired += repairSlab(dt, k, defective);
      std::vector<Eigen::Vector3d> fresh;
      for (const auto& p : conflicts) fresh.emplace_back(p.x(), p.y(), zm);
      for (auto v : defective) {
        vertexDefects(dt, v, k, scratch);
        const bool between = section_[v->info()] < 0;
        for (auto c : scratch) {
          // Around a section vertex the forced-out cells are the obstacle;
          // around a mid-height point (crossing sheets of a saddle, all
          // forced) every cell is split.  The new points go to mid-height.
          if (!between && (c->info() & (kKept | kSoft))) continue;
          Eigen::Vector3d g = Eigen::Vector3d::Zero();
          for (int i = 0; i < 4; ++i)
            g += 0.25 * Eigen::Vector3d(c->vertex(i)->point().x(), c->vertex(i)->point().y(), c->vertex(i)->point().z());
          g.z() = zm;
          fresh.push_back(g);
        }
      }
      if (fresh.empty() || round >= options_.branchingRounds) break;
      const size_t before = dt.number_of_vertices();
      Dt3::Cell_handle hint;
      for (const auto& p : fresh) {
        const size_t count = dt.number_of_vertices();
        auto vh = dt.insert(Point3(p.x(), p.y(), p.z()), hint);
        hint = vh->cell();
        if (dt.number_of_vertices() > count) {
          vh->info() = addMidPoint(p.x(), p.y(), p.z());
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
        if (section_[v->info()] < 0) pinched.push_back(v);
      if (pinched.empty()) break;
      for (auto v : pinched) dt.remove(v);
      unresolved = classify();
      out.repaired += repairSlab(dt, k, defective);
    }
    if (!defective.empty()) out.repaired += repairClusters(dt, k, defective);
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
        if (role(v) == 0) nearA = v - base_[k];
        if (role(v) == 1) nearB = v - base_[k + 1];
      }
      for (int i = 0; i < 4; ++i) {
        const int v = c->vertex(i)->info();
        g += 0.25 * position_[v];
        if (section_[v] < 0 && far(position_[v])) locallyValid = false;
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
    acceptOrReplace(k, locallyValid, out);
    return out;
  }

  PrismSection prismSection(int k) const {
    const SectionMesh& S = sections_[k];
    PrismSection p;
    p.offset = S.offset;
    p.points = &S.points;
    p.base = base_[k];
    p.triangles = S.inner;
    for (const auto& c : S.contours)
      for (size_t i = 0; i < c.size(); ++i) p.contourEdges.push_back({c[i], c[(i + 1) % c.size()]});
    return p;
  }

  // The Delaunay slab stands when it has no local defect left, carries each
  // section's internal triangles exactly (so it closes against the next
  // slab), and its lateral surface is planar pieces (no tunnel, no bubble);
  // otherwise the mid-height prisms (prism_slab.h), valid by construction,
  // take its place.
  void acceptOrReplace(int k, bool locallyValid, SlabOutput& out) {
    const int firstNew = static_cast<int>(position_.size());
    auto sectionOf = [&](int g) { return g < firstNew ? section_[g] : -1; };
    auto inPlane = [&](const std::array<int, 3>& t) {
      const int s = sectionOf(t[0]);
      return s >= 0 && s == sectionOf(t[1]) && s == sectionOf(t[2]);
    };
    bool valid = locallyValid && !options_.prismsOnly;
    if (valid) {
      std::vector<std::array<int, 3>> have, want;
      for (auto t : out.faces)
        if (inPlane(t)) {
          std::sort(t.begin(), t.end());
          have.push_back(t);
        }
      for (int j : {k, k + 1})
        for (auto t : sections_[j].inner) {
          for (int& x : t) x += base_[j];
          std::sort(t.begin(), t.end());
          want.push_back(t);
        }
      std::sort(have.begin(), have.end());
      std::sort(want.begin(), want.end());
      valid = have == want;
    }
    if (valid) {
      std::vector<const std::vector<int>*> contours;
      std::vector<int> bases;
      for (int j : {k, k + 1})
        for (const auto& c : sections_[j].contours) {
          contours.push_back(&c);
          bases.push_back(base_[j]);
        }
      valid = planarPatches(out.faces, inPlane, contours, bases);
    }
    if (valid) return;
    auto prism = prismSlab(prismSection(k), prismSection(k + 1), firstNew);
    if (!prism) return;  // keep the Delaunay slab; the guarantees will say what fails
    for (const auto& p : prism->newPoints) addMidPoint(p.x(), p.y(), p.z());
    out.faces = std::move(prism->faces);
    out.tets = std::move(prism->tets);
    out.prism = true;
  }

  const ContourStack& stack_;
  ReconstructionOptions options_;
  std::vector<SectionMesh> sections_;
  std::vector<int> base_;
  SlabIdTable<Eigen::Vector3d> position_;  // (u, v, offset) per global vertex id
  SlabIdTable<int> section_;               // section per global id, -1 for mid-height points
  int converted_ = 0;                      // Delaunay slabs rebuilt as prisms for cuts or channels
  std::vector<std::vector<Eigen::Vector2d>> drops_;  // per slab, the overlap components its cuts dropped
};

}  // namespace

Result<ContourReconstruction> reconstructFromContours(const ContourStack& stack, const ReconstructionOptions& options,
                                                      const Progress& progress) {
  Reconstructor r(stack, options);
  return r.run(progress);
}

}  // namespace bf
