// Pass 1: each section's conforming Delaunay triangulation and its regions
// (see section_triangulation.h; Boissonnat 1988).
#include "reconstruct/section_triangulation.h"

#include <algorithm>
#include <string>
#include <utility>

#include "core/edge_key.h"

namespace bf {

using section_triangulation::Dt2;
using section_triangulation::Point2;

double SectionMesh::signedDistance(double u, double v, int near) const {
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

PrismSection SectionMesh::prismSection(int base) const {
  PrismSection p;
  p.offset = offset;
  p.points = &points;
  p.base = base;
  p.triangles = inner;
  for (const auto& c : contours)
    for (size_t i = 0; i < c.size(); ++i) p.contourEdges.push_back({c[i], c[(i + 1) % c.size()]});
  return p;
}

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
  for (auto v = out.dt->finite_vertices_begin(); v != out.dt->finite_vertices_end(); ++v)
    handle[v->info()] = v;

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
          return Status::fail(where + ": contour " + std::to_string(c) +
                              ": a contour edge midpoint hits a point");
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
    if (pass > 200)
      return Status::fail(where + ": contour edges do not become Delaunay after 200 splitting passes");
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

}  // namespace bf
