// A macro element on the unit square by Floater's mean value coordinates, with
// CGAL's parameterization package; see square_parameterization.h.
//
// Why CGAL with a border of our own: the interior is
// Mean_value_coordinates_parameterizer_3 (CGAL's Fixed_border_parameterizer_3
// system, one row per vertex: identity rows on the border, w_ii = -sum_j w_ij
// with w_ij = (tan(a/2) + tan(b/2)) / |x_i - x_j| inside).  CGAL's
// Square_border_arc_length_parameterizer_3 takes the four corners but computes
// the border offsets itself (arc length per side) and cannot take given ones,
// which neighbouring macro elements need to agree along a shared side.  Its
// border strategy is only a template argument, so FixedSquareBorder below puts
// values computed here onto the border instead: the same per-side arc length
// as CGAL's by default, or the given side parameters, through one code path.
// The solver is Eigen's SparseLU (direct, factored once for u and v) in place
// of CGAL's default BiCGSTAB with an incomplete LUT: no convergence to trust,
// and faster on a 50 K-vertex disk (0.7 s against 1.2 s, measured); both give
// the tests' linear functions back to rounding.
//
// CGAL does not check its inputs beyond preconditions, so the disk, the corners
// and Floater's conditions are checked here first, with messages, and the map
// after the solve.  The mean value weights are computed here a second time
// (same formula) for that check: CGAL keeps its own inside the matrix.
#include "macro/square_parameterization.h"

#include <CGAL/Eigen_solver_traits.h>
#include <CGAL/Eigen_sparse_matrix.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/Error_code.h>
#include <CGAL/Surface_mesh_parameterization/Mean_value_coordinates_parameterizer_3.h>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <string>
#include <utility>

#include <Eigen/Geometry>

#include "core/union_find.h"

namespace bf {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using VertexD = boost::graph_traits<Mesh>::vertex_descriptor;
using HalfedgeD = boost::graph_traits<Mesh>::halfedge_descriptor;
namespace SMP = CGAL::Surface_mesh_parameterization;
using Fail = Result<SquareParameterization>;

std::string str(long long v) { return std::to_string(v); }

// The border strategy handed to CGAL: the (u,v) of every border vertex is
// already known (indexed like the TriangleMesh, which is also the Surface_mesh's
// vertex order); mark them parameterized.  The square is convex.
struct FixedSquareBorder {
  const std::vector<Eigen::Vector2d>* uv = nullptr;
  template <class UVMap, class IndexMap, class ParameterizedMap>
  SMP::Error_code parameterize(const Mesh& mesh, HalfedgeD bhd, UVMap uvmap, IndexMap, ParameterizedMap vpmap) {
    for (HalfedgeD h : CGAL::halfedges_around_face(bhd, mesh)) {
      const VertexD v = CGAL::target(h, mesh);
      const Eigen::Vector2d& p = (*uv)[v.idx()];
      put(uvmap, v, K::Point_2(p.x(), p.y()));
      put(vpmap, v, true);
    }
    return SMP::OK;
  }
  bool is_border_convex() const { return true; }
};

// Eigen's SparseLU behind CGAL's solver interface.  CGAL solves A Xu = Bu and then A Xv = Bv through
// linear_solver(A, B, X, D), which factors A each time; the matrix is the same object both times, so it is
// factored once (half the time of a 50 K-vertex disk).
using DirectSolver = CGAL::Eigen_solver_traits<
    Eigen::SparseLU<CGAL::Eigen_sparse_matrix<double>::EigenType, Eigen::COLAMDOrdering<int>>>;
class FactorOnceSolver : public DirectSolver {
 public:
  bool linear_solver(const Matrix& A, const Vector& B, Vector& X, NT& D) {
    D = 1;
    if (&A != factored_) {
      if (!factor(A, D)) return false;
      factored_ = &A;
    }
    return DirectSolver::linear_solver(B, X);
  }

 private:
  const Matrix* factored_ = nullptr;
};
using MeanValueParameterizer = SMP::Mean_value_coordinates_parameterizer_3<Mesh, FixedSquareBorder, FactorOnceSolver>;

// The disk's border: loop vertices in the triangles' orientation, and per
// vertex its position in the loop (-1 inside).  Also the interior edges, for
// the dividing-edge check.
struct DiskTopology {
  std::vector<int> loop;
  std::vector<int> loopIndex;
  std::vector<std::pair<int, int>> interiorEdges;
};

// Checks that `m` is a topological disk: every vertex used, edges in one or two
// triangles (twice: once each way), border vertices on exactly one border edge
// each way, one component, one border loop, Euler characteristic 1, and every
// vertex's triangles one fan.
Result<DiskTopology> checkDisk(const TriangleMesh& m) {
  using R = Result<DiskTopology>;
  const int nv = static_cast<int>(m.vertices.size()), nt = static_cast<int>(m.triangles.size());
  if (nt == 0) return R::fail("not a topological disk: the mesh has no triangle");
  std::vector<int> used(nv, 0);
  for (const auto& f : m.triangles)
    for (int c : f) ++used[c];
  for (int v = 0; v < nv; ++v)
    if (used[v] == 0) return R::fail("vertex " + str(v) + " is in no triangle");

  // Directed edges keyed (min, max) << 1 | (a > b), sorted: an undirected edge's uses are adjacent.
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * static_cast<size_t>(nt));
  for (const auto& f : m.triangles)
    for (int c = 0; c < 3; ++c) {
      const std::uint64_t a = static_cast<std::uint32_t>(f[c]), b = static_cast<std::uint32_t>(f[(c + 1) % 3]);
      edges.push_back(((std::min(a, b) << 32 | std::max(a, b)) << 1) | (a > b ? 1 : 0));
    }
  std::sort(edges.begin(), edges.end());
  DiskTopology topo;
  std::vector<int> borderNext(nv, -1);
  long long undirected = 0;
  for (size_t e = 0; e < edges.size();) {
    size_t end = e;
    while (end < edges.size() && (edges[end] >> 1) == (edges[e] >> 1)) ++end;
    const std::uint64_t key = edges[e] >> 1;
    const int lo = static_cast<int>(key >> 32), hi = static_cast<int>(key & 0xffffffffu);
    const std::string name = "edge " + str(lo) + "-" + str(hi);
    ++undirected;
    if (end - e > 2) return R::fail("not a manifold: " + name + " is in " + str(static_cast<long long>(end - e)) + " triangles");
    if (end - e == 2) {
      if ((edges[e] & 1) == (edges[e + 1] & 1))
        return R::fail("not consistently oriented: the two triangles on " + name + " run along it the same way");
      topo.interiorEdges.emplace_back(lo, hi);
    } else {
      const int a = (edges[e] & 1) ? hi : lo, b = (edges[e] & 1) ? lo : hi;  // as its triangle runs along it
      if (borderNext[a] != -1)
        return R::fail("not a manifold: border vertex " + str(a) + " starts two border edges (a pinched vertex)");
      borderNext[a] = b;
    }
    e = end;
  }

  // Border loops, components, Euler characteristic.
  std::vector<uint8_t> seen(nv, 0);
  int loops = 0;
  for (int s = 0; s < nv; ++s) {
    if (borderNext[s] == -1 || seen[s]) continue;
    ++loops;
    for (int v = s; !seen[v]; v = borderNext[v]) {
      seen[v] = 1;
      if (loops == 1) topo.loop.push_back(v);
    }
  }
  UnionFind components(nv);
  int count = nv;
  for (const auto& f : m.triangles) count -= components.unite(f[0], f[1]) + components.unite(f[1], f[2]);
  const long long euler = nv - undirected + nt;
  if (count != 1 || loops != 1 || euler != 1)
    return R::fail("not a topological disk: " + str(count) + (count == 1 ? " component, " : " components, ") +
                   str(loops) + (loops == 1 ? " border loop" : " border loops") + ", Euler characteristic " +
                   str(euler) + " (a disk has 1, 1 and 1)");

  // One fan per vertex: around v, the triangles (v, p, q) link p -> q; walking the links from the border edge
  // v -> b (or from any link inside) must meet all of v's triangles.
  std::vector<int> offsets(nv + 1, 0);
  for (int v = 0; v < nv; ++v) offsets[v + 1] = offsets[v] + used[v];
  std::vector<std::pair<int, int>> links(offsets[nv]);
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (const auto& f : m.triangles)
    for (int c = 0; c < 3; ++c) links[fill[f[c]]++] = {f[(c + 1) % 3], f[(c + 2) % 3]};
  for (int v = 0; v < nv; ++v) {
    const auto begin = links.begin() + offsets[v], end = links.begin() + offsets[v + 1];
    int p = borderNext[v] != -1 ? borderNext[v] : begin->first;
    int walked = 0;
    for (;;) {
      auto it = std::find_if(begin, end, [&](const std::pair<int, int>& l) { return l.first == p; });
      if (it == end) break;
      ++walked;
      p = it->second;
      if (walked > used[v] || (borderNext[v] == -1 && p == begin->first)) break;
    }
    if (walked != used[v])
      return R::fail("not a manifold: the triangles around vertex " + str(v) + " form more than one fan (a pinched vertex)");
  }
  topo.loopIndex.assign(nv, -1);
  for (size_t i = 0; i < topo.loop.size(); ++i) topo.loopIndex[topo.loop[i]] = static_cast<int>(i);
  return topo;
}

// tan(theta / 2) of the angle between a and b: |a x b| / (|a| |b| + a . b), stable near 0 and pi.
double tanHalfAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return a.cross(b).norm() / (a.norm() * b.norm() + a.dot(b));
}

// Floater's weights: per interior vertex i, w_ij = (tan(a/2) + tan(b/2)) / |x_j - x_i| summed over the two
// triangles on edge ij (a, b their angles at i).  Fails on a degenerate triangle at an interior vertex (weight
// undefined) or a weight that is not positive and finite; else the smallest lambda_ij = w_ij / sum_k w_ik.
Result<double> minMeanValueCoordinate(const TriangleMesh& m, const std::vector<int>& loopIndex) {
  const int nv = static_cast<int>(m.vertices.size());
  std::vector<std::vector<std::pair<int, double>>> weights(nv);
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& f = m.triangles[t];
    for (int c = 0; c < 3; ++c) {
      const int i = f[c], j = f[(c + 1) % 3], k = f[(c + 2) % 3];
      if (loopIndex[i] >= 0) continue;
      const Eigen::Vector3d a = m.vertices[j] - m.vertices[i], b = m.vertices[k] - m.vertices[i];
      if (a.cross(b).norm() == 0)
        return Result<double>::fail("mean value weights: triangle " + str(static_cast<long long>(t)) +
                                    " at interior vertex " + str(i) + " is degenerate (zero area)");
      const double h = tanHalfAngle(a, b);
      for (const auto& [n, length] : {std::pair<int, double>{j, a.norm()}, {k, b.norm()}}) {
        auto& w = weights[i];
        auto it = std::find_if(w.begin(), w.end(), [n = n](const auto& e) { return e.first == n; });
        if (it == w.end()) w.emplace_back(n, h / length);
        else it->second += h / length;
      }
    }
  }
  double smallest = 1;
  for (int i = 0; i < nv; ++i) {
    if (loopIndex[i] >= 0) continue;
    double sum = 0;
    for (const auto& [j, w] : weights[i]) {
      if (!(w > 0) || !std::isfinite(w))
        return Result<double>::fail("mean value weights: the weight of edge " + str(i) + "-" + str(j) +
                                    " is not positive and finite (" + std::to_string(w) + ")");
      sum += w;
    }
    for (const auto& e : weights[i]) smallest = std::min(smallest, e.second / sum);
  }
  return smallest;
}

}  // namespace

Result<SquareParameterization> parameterizeOnSquare(const TriangleMesh& mesh, const std::array<int, 4>& corners,
                                                    const SquareSideParameters& sides) {
  if (auto s = validateTriangleMesh(mesh); !s) return Fail::fail("square parameterization: " + s.message());
  auto topo = checkDisk(mesh);
  if (!topo) return Fail::fail("square parameterization: " + topo.message());
  const std::vector<int>& loop = topo->loop;
  const int nv = static_cast<int>(mesh.vertices.size()), nb = static_cast<int>(loop.size());

  // Corners: on the border, distinct, in the loop's order.
  std::array<int, 4> position{};
  for (int i = 0; i < 4; ++i) {
    const int c = corners[i];
    if (c < 0 || c >= nv)
      return Fail::fail("square parameterization: corner " + str(i) + " is vertex " + str(c) + ", not in [0, " +
                        str(nv) + ")");
    if (topo->loopIndex[c] < 0)
      return Fail::fail("square parameterization: corner " + str(i) + " (vertex " + str(c) + ") is not on the border");
    for (int j = 0; j < i; ++j)
      if (corners[j] == c)
        return Fail::fail("square parameterization: corners " + str(j) + " and " + str(i) + " are both vertex " +
                          str(c));
    position[i] = topo->loopIndex[c];
  }
  auto after = [&](int i) { return (position[i] - position[0] + nb) % nb; };  // steps from corner 0 along the loop
  if (!(after(1) < after(2) && after(2) < after(3))) {
    const bool reversed = after(1) > after(2) && after(2) > after(3);
    if (reversed)
      return Fail::fail("square parameterization: the corners run against the border loop (clockwise seen from the "
                        "side the triangles face); give them as corner 0, 3, 2, 1 of this order, or reorient the mesh");
    return Fail::fail("square parameterization: the corners are not in the order of the border loop");
  }
  SquareParameterization out;
  out.border.resize(nb);
  for (int k = 0; k < nb; ++k) out.border[k] = loop[(position[0] + k) % nb];
  for (int i = 0; i < 4; ++i) out.cornerIndex[i] = after(i);

  // The border on the sides: per side its parameters (given or arc length), then the side's line.
  out.uv.assign(nv, Eigen::Vector2d::Zero());
  std::vector<uint8_t> sideBits(nv, 0);  // per border vertex, the sides it is on (a corner is on two)
  for (int s = 0; s < 4; ++s) {
    const int first = out.cornerIndex[s], last = s == 3 ? nb : out.cornerIndex[s + 1];
    const int count = last - first + 1;  // vertices of the side, both corners
    auto vertex = [&](int k) { return out.border[(first + k) % nb]; };
    std::vector<double> t;
    const std::string side = "side " + str(s) + " (corner " + str(s) + " to corner " + str((s + 1) % 4) + ")";
    if (sides.parameters[s].empty()) {
      t.assign(count, 0.0);
      for (int k = 1; k < count; ++k) t[k] = t[k - 1] + (mesh.vertices[vertex(k)] - mesh.vertices[vertex(k - 1)]).norm();
      const double length = t.back();
      if (!(length > 0)) return Fail::fail("square parameterization: " + side + " has zero length");
      for (double& x : t) x /= length;
      t.back() = 1;  // exactly, whatever the rounding of the sum
    } else {
      t = sides.parameters[s];
      if (static_cast<int>(t.size()) != count)
        return Fail::fail("square parameterization: " + side + " has " + str(count) + " vertices but " +
                          str(static_cast<long long>(t.size())) + " parameters were given");
      if (t.front() != 0 || t.back() != 1)
        return Fail::fail("square parameterization: the parameters of " + side + " must run from exactly 0 to exactly 1");
      for (int k = 1; k < count; ++k)
        if (!(t[k] > t[k - 1]))
          return Fail::fail("square parameterization: the parameters of " + side + " do not increase strictly at " +
                            "vertex " + str(k) + " of the side");
    }
    for (int k = 0; k < count; ++k) {
      const double x = t[k];
      const Eigen::Vector2d p = s == 0 ? Eigen::Vector2d(x, 0) : s == 1 ? Eigen::Vector2d(1, x)
                              : s == 2 ? Eigen::Vector2d(1 - x, 1) : Eigen::Vector2d(0, 1 - x);
      out.uv[vertex(k)] = p;
      sideBits[vertex(k)] |= static_cast<uint8_t>(1u << s);
    }
  }

  // Floater's conditions: no interior edge between two vertices of one side (its side of the disk would fold
  // flat onto the square's side), positive weights.
  for (const auto& [a, b] : topo->interiorEdges)
    if (sideBits[a] & sideBits[b]) {
      int s = 0;
      while (!((sideBits[a] & sideBits[b]) >> s & 1)) ++s;
      return Fail::fail("square parameterization: interior edge " + str(a) + "-" + str(b) +
                        " joins two vertices of side " + str(s) +
                        ": the triangles it cuts off would lie flat on the square's side (split that edge)");
    }
  auto lambda = minMeanValueCoordinate(mesh, topo->loopIndex);
  if (!lambda) return Fail::fail("square parameterization: " + lambda.message());
  out.minMeanValueCoordinate = *lambda;

  // The interior: CGAL's mean value system on a Surface_mesh with the TriangleMesh's vertex order.
  if (nb < nv) {
    try {
      Mesh sm;
      sm.reserve(nv, 3 * mesh.triangles.size() / 2 + nb, mesh.triangles.size());
      for (const auto& p : mesh.vertices) sm.add_vertex(K::Point_3(p.x(), p.y(), p.z()));
      for (const auto& f : mesh.triangles)
        if (sm.add_face(VertexD(f[0]), VertexD(f[1]), VertexD(f[2])) == Mesh::null_face())
          return Fail::fail("square parameterization: CGAL's Surface_mesh refused a triangle");
      auto uvmap = sm.add_property_map<VertexD, K::Point_2>("v:bf_uv").first;
      auto vpmap = sm.add_property_map<VertexD, bool>("v:bf_parameterized", false).first;
      auto vimap = sm.add_property_map<VertexD, int>("v:bf_index", 0).first;
      for (VertexD v : sm.vertices()) vimap[v] = static_cast<int>(v.idx());
      HalfedgeD bhd = Mesh::null_halfedge();
      for (HalfedgeD h : sm.halfedges())
        if (sm.is_border(h)) {
          bhd = h;
          break;
        }
      MeanValueParameterizer parameterizer(FixedSquareBorder{&out.uv});
      const SMP::Error_code status = parameterizer.parameterize(sm, bhd, uvmap, vimap, vpmap);
      if (status != SMP::OK)
        return Fail::fail(std::string("square parameterization: CGAL's mean value solve failed: ") +
                          SMP::get_error_message(status));
      for (VertexD v : sm.vertices()) {
        const int i = static_cast<int>(v.idx());
        if (topo->loopIndex[i] >= 0) continue;  // border values stay exactly as set
        out.uv[i] = Eigen::Vector2d(uvmap[v].x(), uvmap[v].y());
      }
    } catch (const std::exception& e) {
      return Fail::fail(std::string("square parameterization: CGAL: ") + e.what());
    }
  }

  // The check of the map.  Interior vertices are convex combinations of their neighbours, so inside the square up
  // to the solve's rounding: within 1e-12 they are moved onto it, beyond that (or not finite) it is a failure.
  for (int i = 0; i < nv; ++i) {
    if (topo->loopIndex[i] >= 0) continue;
    for (int a = 0; a < 2; ++a) {
      double& x = out.uv[i][a];
      if (!std::isfinite(x) || x < -1e-12 || x > 1 + 1e-12)
        return Fail::fail("square parameterization: the solve put vertex " + str(i) + " at (" +
                          std::to_string(out.uv[i].x()) + ", " + std::to_string(out.uv[i].y()) + "), outside the square");
      if (x < 0 || x > 1) {
        x = std::clamp(x, 0.0, 1.0);
        ++out.clampedVertices;
      }
    }
  }
  const std::array<Eigen::Vector2d, 4> square = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1),
                                                 Eigen::Vector2d(0, 1)};
  for (int i = 0; i < 4; ++i)
    if (out.uv[corners[i]] != square[i]) return Fail::fail("square parameterization: corner " + str(i) + " is off its place");
  // Orientation by CGAL's exact predicate on the (u,v) doubles: counter-clockwise, as the 3D triangles turn
  // seen from their side.  All positive with the border going once round the square's boundary makes the map
  // one-to-one (its degree is 1 everywhere inside); the areas then sum to 1.
  int flipped = 0, degenerate = 0, firstBad = -1;
  double smallest = 1;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& f = mesh.triangles[t];
    const Eigen::Vector2d &a = out.uv[f[0]], &b = out.uv[f[1]], &c = out.uv[f[2]];
    const CGAL::Orientation o = CGAL::orientation(K::Point_2(a.x(), a.y()), K::Point_2(b.x(), b.y()),
                                                  K::Point_2(c.x(), c.y()));
    if (o != CGAL::LEFT_TURN) {
      (o == CGAL::RIGHT_TURN ? flipped : degenerate) += 1;
      if (firstBad < 0) firstBad = static_cast<int>(t);
    }
    const Eigen::Vector2d e1 = b - a, e2 = c - a;
    smallest = std::min(smallest, 0.5 * (e1.x() * e2.y() - e1.y() * e2.x()));
  }
  out.minAreaRatio = smallest * static_cast<double>(mesh.triangles.size());
  if (flipped + degenerate > 0)
    return Fail::fail("square parameterization: the map is not one-to-one: " + str(flipped) + " flipped and " +
                      str(degenerate) + " degenerate (u,v) triangles of " +
                      str(static_cast<long long>(mesh.triangles.size())) + " (first: triangle " + str(firstBad) + ")");
  return out;
}

}  // namespace bf
