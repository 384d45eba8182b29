// Checks of a contour reconstruction (see surface_guarantees.h): edge and
// vertex-link counting for closedness, manifoldness and orientation; Euler
// characteristics of the surface components and of the tetrahedral complex;
// divergence-theorem volume; contour containment by vertex identity and
// exact coordinates.
//
// Counting is done on sorted arrays and per-vertex stars (compressed rows),
// not hash sets: a Colin27 surface has 1.5 M triangles over 5 M tetrahedra,
// and hashing their edges and faces cost more than reconstructing them.  Each
// count is the same count (distinct edges, distinct faces, uses per edge), so
// the results do not depend on how it is made.  The surface, the solid and the
// containment checks are independent and run side by side (core/parallel.h).
#include "surfaces/surface_guarantees.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numeric>
#include <utility>

#include "core/parallel.h"

namespace bf {
namespace {

inline std::uint64_t key2(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

void sortUnique(std::vector<std::uint64_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

// Segment distance in section coordinates, for Steiner points on input edges.
double distanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  const double t = std::clamp((p - a).dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
  return (a + t * d - p).norm();
}

void checkContainment(const TriangleMesh& mesh, const ContourStack& stack, const ContourEmbedding& emb,
                      SurfaceGuarantees& g) {
  auto problem = [&](std::string m) {
    if (g.containmentProblem.empty()) g.containmentProblem = std::move(m);
  };
  const int n = static_cast<int>(stack.sections.size());
  const int nv = static_cast<int>(mesh.vertices.size());
  if (static_cast<int>(emb.vertexSection.size()) != nv || static_cast<int>(emb.contourVertices.size()) != n) {
    problem("embedding does not match the surface or the stack");
    return;
  }
  // Edge sets per section as sorted, duplicate-free key arrays.
  std::vector<std::vector<std::uint64_t>> contourEdges(n);
  for (int k = 0; k < n; ++k) {
    const Section& s = stack.sections[k];
    if (emb.contourVertices[k].size() != s.contours.size()) {
      problem("section " + std::to_string(k) + ": contour count differs");
      continue;
    }
    for (size_t c = 0; c < s.contours.size(); ++c) {
      const auto& ids = emb.contourVertices[k][c];
      const auto& in = emb.contourInputPoint[k][c];
      const std::string where = "section " + std::to_string(k) + ", contour " + std::to_string(c);
      std::vector<char> seen(s.contours[c].size(), 0);
      int lastInput = -1;
      for (size_t i = 0; i < ids.size(); ++i) {
        const int v = ids[i];
        if (v < 0 || v >= nv) {
          problem(where + ": point " + std::to_string(i) + " is not a surface vertex");
          continue;
        }
        if (emb.vertexSection[v] != k) problem(where + ": a contour vertex is not on its section");
        if (in[i] >= 0) {
          const int p = in[i];
          if (p >= static_cast<int>(seen.size()) || seen[p] || p < lastInput)
            problem(where + ": input points out of order");
          else
            seen[p] = 1;
          lastInput = p;
          const Eigen::Vector3d expected = stack.toWorld(s.offset, s.contours[c][p]);
          if (mesh.vertices[v] != expected) problem(where + ", point " + std::to_string(p) + ": vertex moved");
        } else {
          ++g.steinerPoints;
          // It must lie on the input edge from the previous input point to the next.
          const int a = lastInput < 0 ? 0 : lastInput;
          const int b = (a + 1) % static_cast<int>(s.contours[c].size());
          const double d = distanceToSegment(mesh.vertices[v], stack.toWorld(s.offset, s.contours[c][a]),
                                             stack.toWorld(s.offset, s.contours[c][b]));
          if (d > 1e-9) problem(where + ": an inserted point is off its input edge by " + std::to_string(d) + " mm");
        }
        contourEdges[k].push_back(key2(v, ids[(i + 1) % ids.size()]));
      }
      if (std::count(seen.begin(), seen.end(), 1) != static_cast<long>(seen.size()))
        problem(where + ": an input point is missing from the surface");
    }
  }
  // Surface edges and triangles in section planes.
  std::vector<std::vector<std::uint64_t>> surfaceEdges(n);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const int s0 = emb.vertexSection[tri[0]], s1 = emb.vertexSection[tri[1]], s2 = emb.vertexSection[tri[2]];
    if (s0 >= 0 && s0 == s1 && s1 == s2 && s0 != 0 && s0 != n - 1)
      problem("triangle " + std::to_string(t) + " lies in the inner section " + std::to_string(s0));
    // The caps' own inner edges are not where the surface meets the plane
    // transversally: collect plane edges of the other triangles.
    if (s0 >= 0 && s0 == s1 && s1 == s2) continue;
    for (int e = 0; e < 3; ++e) {
      const int a = tri[e], b = tri[(e + 1) % 3];
      const int sa = emb.vertexSection[a];
      if (sa >= 0 && sa == emb.vertexSection[b]) surfaceEdges[sa].push_back(key2(a, b));
    }
  }
  for (int k = 0; k < n; ++k) {
    sortUnique(contourEdges[k]);
    sortUnique(surfaceEdges[k]);
    if (!std::includes(contourEdges[k].begin(), contourEdges[k].end(), surfaceEdges[k].begin(), surfaceEdges[k].end()))
      problem("section " + std::to_string(k) + ": the surface has an edge in the section plane that is not a contour edge");
    if (!std::includes(surfaceEdges[k].begin(), surfaceEdges[k].end(), contourEdges[k].begin(), contourEdges[k].end()))
      problem("section " + std::to_string(k) + ": a contour edge is not a surface edge");
  }
  g.containment = g.containmentProblem.empty();
  g.exactInputVertices = g.containment && g.steinerPoints == 0;
}

// Closed, manifold, oriented; components with their Euler characteristic,
// genus and signed volume; area.  Returns whether every component's Euler
// characteristic is even.
bool checkSurface(const TriangleMesh& mesh, SurfaceGuarantees& g) {
  const int nv = static_cast<int>(mesh.vertices.size());
  const int nt = static_cast<int>(mesh.triangles.size());
  // The star of each vertex v: per corner at v, the link edge b -> c of its
  // triangle (v, b, c).  v -> b and c -> v are the triangle's two half-edges at v.
  std::vector<int> offset(nv + 1, 0);
  for (const auto& t : mesh.triangles)
    for (int c = 0; c < 3; ++c) ++offset[t[c] + 1];
  for (int v = 0; v < nv; ++v) offset[v + 1] += offset[v];
  std::vector<std::pair<int, int>> link(offset[nv]);
  {
    std::vector<int> fill(offset.begin(), offset.end() - 1);
    for (const auto& t : mesh.triangles)
      for (int c = 0; c < 3; ++c) link[fill[t[c]]++] = {t[(c + 1) % 3], t[(c + 2) % 3]};
  }
  // Edges {a, b}, a < b, are counted at a: each half-edge a -> b is the
  // out-edge of one corner at a, each b -> a the in-edge of one, so `uses` is
  // the number of triangles on the edge and `balance` (a -> b minus b -> a)
  // is 0 when they traverse it in opposite directions.  Per edge, its lower
  // vertex is kept for the component count below.
  std::vector<int> edgeLow;
  edgeLow.reserve(3 * static_cast<size_t>(nt) / 2 + 1);
  std::vector<std::pair<int, int>> half;  // (other vertex, +1 out / -1 in)
  std::vector<std::pair<int, int>> star;  // the link edges of one vertex, by start
  for (int v = 0; v < nv; ++v) {
    const int begin = offset[v], end = offset[v + 1];
    if (begin == end) continue;  // unused vertex: not part of the surface
    half.clear();
    for (int i = begin; i < end; ++i) {
      if (link[i].first > v) half.emplace_back(link[i].first, 1);
      if (link[i].second > v) half.emplace_back(link[i].second, -1);
      if (link[i].first == v) half.emplace_back(v, -1);  // a degenerate triangle's edge v -> v
    }
    std::sort(half.begin(), half.end());
    for (size_t i = 0; i < half.size();) {
      size_t j = i;
      int balance = 0;
      while (j < half.size() && half[j].first == half[i].first) balance += half[j++].second;
      const size_t uses = j - i;
      if (uses == 1) ++g.boundaryEdges;
      if (uses != 2) ++g.nonManifoldEdges;
      if (uses == 2 && balance != 0) ++g.misorientedEdges;
      edgeLow.push_back(v);
      i = j;
    }
    // The link edges must form one cycle: no two start at the same vertex,
    // and following them from the first returns to it after all of them.
    star.assign(link.begin() + begin, link.begin() + end);
    std::sort(star.begin(), star.end());
    bool ok = true;
    for (size_t i = 1; i < star.size() && ok; ++i)
      if (star[i].first == star[i - 1].first) ok = false;
    if (ok) {
      const int first = link[begin].first;
      int steps = 0, cur = first;
      do {
        auto it = std::lower_bound(star.begin(), star.end(), std::make_pair(cur, -1));
        if (it == star.end() || it->first != cur) {
          ok = false;
          break;
        }
        cur = it->second;
        ++steps;
      } while (cur != first && steps <= end - begin);
      ok = ok && steps == end - begin && cur == first;
    }
    if (!ok) {
      ++g.nonManifoldVertices;
      if (g.nonManifoldAt.size() < 16) g.nonManifoldAt.push_back(mesh.vertices[v]);
    }
  }
  g.closed = g.boundaryEdges == 0 && nt > 0;
  g.manifold = g.nonManifoldEdges == 0 && g.nonManifoldVertices == 0 && nt > 0;
  g.oriented = g.manifold && g.misorientedEdges == 0;

  // Components by shared vertices, numbered by their lowest used vertex;
  // Euler characteristic and signed volume each.
  UnionFind uf(nv);
  for (const auto& t : mesh.triangles) {
    uf.unite(t[0], t[1]);
    uf.unite(t[1], t[2]);
  }
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  for (const auto& p : mesh.vertices) center += p;
  if (nv) center /= nv;
  std::vector<int> compOf(nv, -1);  // per union-find root
  std::vector<long> cv, ce, cf;
  auto comp = [&](int v) {
    int& c = compOf[uf.find(v)];
    if (c < 0) {
      c = static_cast<int>(cv.size());
      cv.push_back(0), ce.push_back(0), cf.push_back(0);
      g.componentVolume.push_back(0);
    }
    return c;
  };
  for (int v = 0; v < nv; ++v)
    if (offset[v + 1] > offset[v]) ++cv[comp(v)];
  for (int low : edgeLow) ++ce[comp(low)];
  for (const auto& t : mesh.triangles) {
    const int c = comp(t[0]);
    ++cf[c];
    const Eigen::Vector3d a = mesh.vertices[t[0]] - center, b = mesh.vertices[t[1]] - center,
                          d = mesh.vertices[t[2]] - center;
    g.componentVolume[c] += a.dot(b.cross(d)) / 6.0;
    g.area += 0.5 * (b - a).cross(d - a).norm();
  }
  g.components = static_cast<int>(cv.size());
  bool evenChi = true;
  for (int c = 0; c < g.components; ++c) {
    const long chi = cv[c] - ce[c] + cf[c];
    g.eulerCharacteristic += static_cast<int>(chi);
    if ((2 - chi) % 2 != 0) evenChi = false;
    g.componentGenus.push_back(static_cast<int>((2 - chi) / 2));
    g.genus += g.componentGenus.back();
    g.enclosedVolume += g.componentVolume[c];
    if (g.componentVolume[c] < 0) ++g.cavities;
  }
  g.outward = g.oriented && g.enclosedVolume > 0;
  return evenChi;
}

// The tetrahedral complex: volume (every tetrahedron positive) and
// V - E + F - T.  Distinct edges and faces are counted at their lowest
// vertex over that vertex's tetrahedra.
void checkSolid(const TetrahedralSolid& solid, SurfaceGuarantees& g, bool& positive) {
  positive = true;
  const int nv = static_cast<int>(solid.vertices.size());
  for (const auto& t : solid.tetrahedra) {
    const Eigen::Vector3d a = solid.vertices[t[0]], b = solid.vertices[t[1]], c = solid.vertices[t[2]],
                          d = solid.vertices[t[3]];
    const double vol = (b - a).cross(c - a).dot(d - a) / 6.0;
    // Slivers of a Delaunay triangulation can be positive only in exact
    // arithmetic: allow rounding-level negatives, relative to the edge size.
    const double edge = std::max({(b - a).norm(), (c - a).norm(), (d - a).norm(), (c - b).norm(),
                                  (d - b).norm(), (d - c).norm()});
    if (!(vol > -1e-12 * edge * edge * edge) || !std::isfinite(vol)) positive = false;
    g.solidVolume += vol;
  }
  std::vector<int> offset(nv + 1, 0);
  for (const auto& t : solid.tetrahedra)
    for (int i = 0; i < 4; ++i) ++offset[t[i] + 1];
  for (int v = 0; v < nv; ++v) offset[v + 1] += offset[v];
  std::vector<int> star(offset[nv]);
  {
    std::vector<int> fill(offset.begin(), offset.end() - 1);
    for (size_t t = 0; t < solid.tetrahedra.size(); ++t)
      for (int i = 0; i < 4; ++i) star[fill[solid.tetrahedra[t][i]]++] = static_cast<int>(t);
  }
  long used = 0, edges = 0, faces = 0;
  std::vector<int> mark(nv, -1);        // mark[w] == v: edge {v, w} counted
  std::vector<std::uint64_t> opposite;  // faces {v, a, b}, v <= a <= b, as (a, b)
  for (int v = 0; v < nv; ++v) {
    if (offset[v] == offset[v + 1]) continue;
    ++used;
    opposite.clear();
    for (int i = offset[v]; i < offset[v + 1]; ++i) {
      // The tetrahedron's vertices above v: its edges and faces lowest at v.
      std::array<int, 4> t = solid.tetrahedra[star[i]];
      std::sort(t.begin(), t.end());
      int p = 0;
      while (t[p] != v) ++p;
      for (int q = p + 1; q < 4; ++q) {
        if (mark[t[q]] != v) {
          mark[t[q]] = v;
          ++edges;
        }
        for (int r = q + 1; r < 4; ++r) opposite.push_back(key2(t[q], t[r]));
      }
    }
    sortUnique(opposite);
    faces += static_cast<long>(opposite.size());
  }
  g.solidEulerCharacteristic =
      static_cast<int>(used - edges + faces - static_cast<long>(solid.tetrahedra.size()));
}

}  // namespace

SurfaceGuarantees checkSurfaceGuarantees(const TriangleMesh& mesh, const TetrahedralSolid& solid,
                                         const ContourStack& stack, const ContourEmbedding& emb) {
  // Three independent parts, each writing its own fields of its own copy.
  SurfaceGuarantees g, fromSolid, fromContours;
  bool positive = true, evenChi = true;
  parallelInvoke({[&] { evenChi = checkSurface(mesh, g); }, [&] { checkSolid(solid, fromSolid, positive); },
                  [&] { checkContainment(mesh, stack, emb, fromContours); }});
  g.solidEulerCharacteristic = fromSolid.solidEulerCharacteristic;
  g.solidVolume = fromSolid.solidVolume;
  g.containment = fromContours.containment;
  g.exactInputVertices = fromContours.exactInputVertices;
  g.steinerPoints = fromContours.steinerPoints;
  g.containmentProblem = std::move(fromContours.containmentProblem);

  const double scale = std::max(std::abs(g.solidVolume), 1e-300);
  g.volumeMatches = positive && std::abs(g.enclosedVolume - g.solidVolume) <= 1e-7 * scale;
  g.topologyConsistent = g.manifold && evenChi && g.eulerCharacteristic == 2 * g.solidEulerCharacteristic;
  return g;
}

SurfaceGuarantees checkClosedSurface(const TriangleMesh& mesh) {
  SurfaceGuarantees g;
  checkSurface(mesh, g);
  return g;
}

void SurfaceGuarantees::checkExpectedTopology(const SolidTopology& expected) {
  expectedTopologyChecked = true;
  expectedTopology = expected;
  expectedTopologyMet = topology() == expected;
}

std::string SurfaceGuarantees::firstFailure() const {
  if (!closed) return "closed";
  if (!manifold) return "manifold";
  if (!oriented) return "oriented";
  if (!outward) return "outward";
  if (!containment) return "containment";
  if (!volumeMatches) return "volume";
  if (!topologyConsistent) return "topology";
  if (expectedTopologyChecked && !expectedTopologyMet) return "solid-topology";
  if (!selfIntersectionChecked || !selfIntersectionFree) return "self-intersection";
  return "";
}

std::string SurfaceGuarantees::failureDetail() const {
  const std::string failed = firstFailure();
  auto counts = [](const SolidTopology& t) {
    return std::to_string(t.components) + " component" + (t.components == 1 ? "" : "s") + ", genus " +
           std::to_string(t.genus) + ", " + std::to_string(t.cavities) + " cavit" + (t.cavities == 1 ? "y" : "ies");
  };
  if (failed == "closed") return std::to_string(boundaryEdges) + " boundary edges";
  if (failed == "manifold")
    return std::to_string(nonManifoldEdges) + " non-manifold edges, " + std::to_string(nonManifoldVertices) +
           " non-manifold vertices";
  if (failed == "oriented") return std::to_string(misorientedEdges) + " misoriented edges";
  if (failed == "outward") return "enclosed volume " + std::to_string(enclosedVolume) + " mm3";
  if (failed == "containment") return containmentProblem;
  if (failed == "volume")
    return "surface encloses " + std::to_string(enclosedVolume) + " mm3, tetrahedra " + std::to_string(solidVolume) +
           " mm3";
  if (failed == "topology")
    return "surface Euler characteristic " + std::to_string(eulerCharacteristic) + ", solid " +
           std::to_string(solidEulerCharacteristic);
  if (failed == "solid-topology")
    return "surface has " + counts(topology()) + "; the object has " + counts(expectedTopology);
  if (failed == "self-intersection") return selfIntersectionChecked ? "triangles intersect" : "not checkable";
  return "";
}

Json SurfaceGuarantees::toJson() const {
  Json j = Json::object();
  j.set("all_met", firstFailure().empty());
  j.set("first_failure", firstFailure());
  j.set("closed", closed).set("boundary_edges", boundaryEdges);
  j.set("manifold", manifold).set("non_manifold_edges", nonManifoldEdges).set("non_manifold_vertices", nonManifoldVertices);
  if (!nonManifoldAt.empty()) {
    Json at = Json::array();
    for (const auto& p : nonManifoldAt) at.push(Json::numbers(p.data(), p.data() + 3));
    j.set("non_manifold_vertices_at", at);
  }
  j.set("oriented", oriented).set("misoriented_edges", misorientedEdges).set("outward", outward);
  j.set("containment", containment).set("exact_input_vertices", exactInputVertices).set("steiner_points", steinerPoints);
  if (!containmentProblem.empty()) j.set("containment_problem", containmentProblem);
  j.set("self_intersection_free", selfIntersectionChecked ? Json(selfIntersectionFree) : Json());
  j.set("volume_matches", volumeMatches).set("enclosed_volume_mm3", enclosedVolume).set("solid_volume_mm3", solidVolume);
  j.set("area_mm2", area);
  j.set("topology_consistent", topologyConsistent).set("components", components).set("genus", genus);
  j.set("cavities", cavities);
  if (expectedTopologyChecked) {
    Json e = Json::object();
    e.set("components", expectedTopology.components).set("genus", expectedTopology.genus);
    e.set("cavities", expectedTopology.cavities);
    j.set("expected_topology", e).set("expected_topology_met", expectedTopologyMet);
  }
  j.set("euler_characteristic", eulerCharacteristic).set("solid_euler_characteristic", solidEulerCharacteristic);
  j.set("component_genus", Json::numbers(componentGenus.begin(), componentGenus.end()));
  return j;
}

}  // namespace bf
