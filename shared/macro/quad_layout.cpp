// The conforming quad layout: face graph, split plan, straight cuts in each
// face's polygon map, macro elements and their sides (see quad_layout.h).
#include "macro/quad_layout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>
#include <unordered_set>

#include <Eigen/Geometry>

#include "core/edge_key.h"
#include "macro/polygon_parameterization.h"

namespace bf {
namespace {

struct Chain {
  std::vector<int> v;    // node ... node
  int left = -1, right = -1;  // face left of v[0] -> v[1] (the triangle holding that half-edge), and right
};

std::vector<std::vector<int>> vertexTriangles(const TriangleMesh& mesh) {
  std::vector<std::vector<int>> out(mesh.vertices.size());
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t)
    for (int v : mesh.triangles[t]) out[v].push_back(t);
  return out;
}

class Layouter {
 public:
  Layouter(LayoutMesh& mesh) : lm_(mesh) {}

  int labelOf(int a, int b) const {  // face left of a -> b, -1 outside / none
    const int t = lm_.triangleOf(a, b);
    return t < 0 ? -1 : lm_.labels()[t];
  }
  bool isBoundary(int a, int b) const { return labelOf(a, b) != labelOf(b, a); }

  void growNodeKinds() {
    if (nodeKind_.size() < static_cast<size_t>(lm_.vertexCount()))
      nodeKind_.resize(lm_.vertexCount(), LayoutNodeKind::None);
  }

  // Nodes: vertices where three or more faces (the outside counted as one) meet.
  void findJunctions() {
    growNodeKinds();
    const auto vt = vertexTriangles(lm_.mesh());
    for (int v = 0; v < lm_.vertexCount(); ++v) {
      int a = -3, b = -3;
      bool three = false;
      for (int t : vt[v]) {
        const int l = lm_.labels()[t];
        if (l == a || l == b) continue;
        if (a == -3) a = l;
        else if (b == -3) b = l;
        else three = true;
      }
      if (three) nodeKind_[v] = LayoutNodeKind::Junction;
    }
  }

  std::vector<int> boundaryNeighbours(int v, const std::vector<std::vector<int>>& vt) const {
    std::vector<int> out;
    for (int t : vt[v])
      for (int w : lm_.mesh().triangles[t])
        if (w != v && isBoundary(v, w) && std::find(out.begin(), out.end(), w) == out.end()) out.push_back(w);
    return out;
  }

  // Chains between nodes; a loop without node gets three (Extra) first.
  Status buildChains() {
    for (int attempt = 0; attempt < 3; ++attempt) {
      growNodeKinds();
      chains_.clear();
      const auto vt = vertexTriangles(lm_.mesh());
      std::unordered_set<std::uint64_t> done;
      auto walk = [&](int start, int next) {
        Chain c;
        c.v = {start, next};
        c.left = labelOf(start, next);
        c.right = labelOf(next, start);
        done.insert(edgeKey(start, next));
        int prev = start, cur = next;
        while (nodeKind_[cur] == LayoutNodeKind::None && cur != start) {
          int step = -1;
          for (int w : boundaryNeighbours(cur, vt))
            if (w != prev && !done.count(edgeKey(cur, w))) step = w;
          if (step < 0) break;
          done.insert(edgeKey(cur, step));
          c.v.push_back(step);
          prev = cur;
          cur = step;
        }
        return c;
      };
      for (int v = 0; v < lm_.vertexCount(); ++v) {
        if (nodeKind_[v] == LayoutNodeKind::None) continue;
        for (int w : boundaryNeighbours(v, vt))
          if (!done.count(edgeKey(v, w))) chains_.push_back(walk(v, w));
      }
      // Loops with no node.
      bool added = false;
      for (int v = 0; v < lm_.vertexCount(); ++v) {
        if (nodeKind_[v] != LayoutNodeKind::None) continue;
        for (int w : boundaryNeighbours(v, vt)) {
          if (done.count(edgeKey(v, w))) continue;
          Chain loop = walk(v, w);
          if (loop.v.back() != loop.v.front())
            return Status::fail("a border between faces ends at vertex " + std::to_string(loop.v.back()) +
                                " without meeting a node (a face is not a disk)");
          if (!markAlong(loop.v, {0.0, 1.0 / 3, 2.0 / 3}, LayoutNodeKind::Extra)) return Status::fail("loop too short");
          added = true;
          break;
        }
        if (added) break;
      }
      if (!added) {
        if (Status s = buildCycles(); !s) return s;
        // A face with one chain (a loop through one node) gets two more nodes.
        bool more = false;
        for (const auto& cycle : cycles_)
          if (cycle.size() == 1) {
            const Chain& c = chains_[std::abs(cycle[0]) - 1];
            markAlong(c.v, {1.0 / 3, 2.0 / 3}, LayoutNodeKind::Extra);
            more = true;
          }
        if (!more) return Status::ok();
      }
    }
    return buildCycles();
  }

  // Per face, its chains in border order: +k = chain k-1 as stored, -k = reversed.
  Status buildCycles() {
    cycles_.assign(faces_, {});
    std::vector<std::unordered_map<int, int>> startOf(faces_);
    for (int c = 0; c < static_cast<int>(chains_.size()); ++c) {
      const Chain& ch = chains_[c];
      if (ch.left >= 0) startOf[ch.left][ch.v.front()] = c + 1;
      if (ch.right >= 0) startOf[ch.right][ch.v.back()] = -(c + 1);
    }
    for (int f = 0; f < faces_; ++f) {
      if (startOf[f].empty()) return Status::fail("face " + std::to_string(f) + " has no border");
      int first = startOf[f].begin()->second, cur = first;
      for (size_t guard = 0; guard <= startOf[f].size(); ++guard) {
        cycles_[f].push_back(cur);
        const Chain& ch = chains_[std::abs(cur) - 1];
        const int end = cur > 0 ? ch.v.back() : ch.v.front();
        auto it = startOf[f].find(end);
        if (it == startOf[f].end()) return Status::fail("face " + std::to_string(f) + ": its border is not closed");
        cur = it->second;
        if (cur == first) break;
      }
      if (cycles_[f].size() != startOf[f].size())
        return Status::fail("face " + std::to_string(f) + " (gyrus " + std::to_string(gyrusOfFace_[f]) +
                            ") has " + std::to_string(startOf[f].size() - cycles_[f].size() + 1) +
                            " border loops, not a disk");
    }
    return Status::ok();
  }

  // Marks vertices at arc-length fractions of a vertex chain as nodes, splitting an edge where no
  // vertex is near enough (a quarter of the local edge).  Fraction 0 marks the first vertex.
  bool markAlong(std::vector<int> chain, const std::vector<double>& fractions, LayoutNodeKind kind) {
    const bool closed = chain.front() == chain.back();
    std::vector<double> s(chain.size(), 0);
    for (size_t i = 1; i < chain.size(); ++i)
      s[i] = s[i - 1] + (lm_.mesh().vertices[chain[i]] - lm_.mesh().vertices[chain[i - 1]]).norm();
    const double length = s.back();
    if (!(length > 0)) return false;
    std::vector<std::pair<int, int>> splits;  // edge index, vertex made
    for (double f : fractions) {
      const double target = f * length;
      size_t e = 0;
      while (e + 2 < chain.size() && s[e + 1] < target) ++e;
      const double edge = s[e + 1] - s[e];
      int v;
      if (target - s[e] <= 0.25 * edge && (e > 0 || f == 0.0 || closed)) v = chain[e];
      else if (s[e + 1] - target <= 0.25 * edge && e + 2 < chain.size()) v = chain[e + 1];
      else {
        v = lm_.splitEdge(chain[e], chain[e + 1], (target - s[e]) / edge);
        // Keep the chain current for the next fractions.
        chain.insert(chain.begin() + e + 1, v);
        s.insert(s.begin() + e + 1, target);
      }
      growNodeKinds();
      if (nodeKind_[v] < kind) nodeKind_[v] = kind;
      midpointOf_ = v;
    }
    return true;
  }

  // The angle of face f at vertex v: the sum of the angles at v of f's triangles (radians).
  double faceAngleAt(int f, int v, const std::vector<std::vector<int>>& vt) const {
    double sum = 0;
    for (int t : vt[v]) {
      if (lm_.labels()[t] != f) continue;
      const auto& tr = lm_.mesh().triangles[t];
      const int k = tr[0] == v ? 0 : tr[1] == v ? 1 : 2;
      const Eigen::Vector3d a = lm_.mesh().vertices[tr[(k + 1) % 3]] - lm_.mesh().vertices[v],
                            b = lm_.mesh().vertices[tr[(k + 2) % 3]] - lm_.mesh().vertices[v];
      sum += std::atan2(a.cross(b).norm(), a.dot(b));
    }
    return sum;
  }

  // A digon whose border with the non-neocortex passes a reflex point (the pole of a polar gyrus cut
  // open by the medial wall: some 300 degrees) would make an element with that point inside a side or,
  // as the digon's midpoint, a corner of 300 degrees, and its hexahedra fold.  The point becomes a
  // node: the face is a triangle with one reflex corner, which the cutting below opens by a cut to the
  // opposite side's middle.  Returns how many were marked.
  int markReflexBorderCorners() {
    const auto vt = vertexTriangles(lm_.mesh());
    int marked = 0;
    for (int f = 0; f < faces_; ++f) {
      if (cycles_[f].size() != 2) continue;
      for (int c : cycles_[f]) {
        const Chain& ch = chains_[std::abs(c) - 1];
        if ((ch.left == f ? ch.right : ch.left) != -1 || ch.v.front() == ch.v.back()) continue;
        int best = -1;
        double bestAngle = 0;
        for (size_t i = 1; i + 1 < ch.v.size(); ++i)
          if (const double a = faceAngleAt(f, ch.v[i], vt); a > bestAngle) bestAngle = a, best = ch.v[i];
        if (best >= 0 && bestAngle > kReflexAngle) {
          nodeKind_[best] = LayoutNodeKind::Extra;
          reflex_.insert(best);
          ++marked;
        }
      }
    }
    return marked;
  }

  // An interior angle above 240 degrees cannot be one quadrilateral's corner and still give hexahedra
  // of positive Jacobian; 180-degree points on a straight border are far below it.
  static constexpr double kReflexAngle = 4 * M_PI / 3;
  std::unordered_set<int> reflex_;

  LayoutMesh& lm_;
  int faces_ = 0;
  std::vector<int> gyrusOfFace_;
  std::vector<LayoutNodeKind> nodeKind_;
  std::vector<Chain> chains_;
  std::vector<std::vector<int>> cycles_;
  int midpointOf_ = -1;
};

// Cuts face triangles `tris` along the straight segment p -> q of the map uv; appends the new
// triangles to tris and the cut's edges to `constrained`.
// `fixed`: the face's border and earlier cuts, which a cut may end at (p, q) but not run through or snap to.
Status cutSegment(LayoutMesh& lm, std::vector<Eigen::Vector2d>& uv, std::vector<int>& tris, int p, int q,
                  std::unordered_set<std::uint64_t>& constrained, double h, std::unordered_set<int>& fixed,
                  const Eigen::Vector2d& hub = Eigen::Vector2d::Zero(), double hubRadius = 0,
                  std::vector<int>* path = nullptr) {
  const Eigen::Vector2d P = uv[p], d = uv[q] - uv[p];
  const double len2 = d.squaredNorm();
  if (!(len2 > 0)) return Status::fail("a cut of zero length");
  const Eigen::Vector2d normal = Eigen::Vector2d(-d.y(), d.x()) / std::sqrt(len2);
  std::unordered_map<int, int> side;
  auto f = [&](int v) { return normal.dot(uv[v] - P); };
  auto lambda = [&](int v) { return d.dot(uv[v] - P) / len2; };
  for (int t : tris)
    for (int v : lm.mesh().triangles[t]) {
      const double x = f(v);
      side[v] = std::abs(x) < 1e-12 * h && !fixed.count(v) ? 0 : (x >= 0 ? 1 : -1);
    }
  side[p] = side[q] = 0;
  auto crossing = [&](int a, int b, double& t, double& lam) {
    t = f(a) / (f(a) - f(b));
    lam = lambda(a) + t * (lambda(b) - lambda(a));
    // A little past the ends: where an end lies on the face's border the last crossing can round to just past it.
    return lam > -0.02 && lam < 1.02;
  };
  // Snap: a crossing within a tenth of its edge from a vertex goes through the vertex (no slivers).
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::tuple<int, int, double>> splits;
    std::unordered_set<std::uint64_t> seen;
    for (int t : tris)
      for (int k = 0; k < 3; ++k) {
        const int a = lm.mesh().triangles[t][k], b = lm.mesh().triangles[t][(k + 1) % 3];
        if (side[a] * side[b] >= 0 || !seen.insert(edgeKey(a, b)).second) continue;
        double tt, lam;
        if (!crossing(a, b, tt, lam)) continue;
        if (pass == 0) {
          // Not near the hub the cuts share: there the cuts are closer than an edge, and only exact crossing
          // points keep them from crossing each other.
          auto free = [&](int v) { return !fixed.count(v) && (uv[v] - hub).norm() > hubRadius; };
          if (tt < 0.1 && free(a)) side[a] = 0;
          else if (tt > 0.9 && free(b)) side[b] = 0;
        } else {
          // Never at an end (a flat piece): where snapping is not allowed the crossing may be that close.
          splits.emplace_back(a, b, std::clamp(tt, 1e-3, 1 - 1e-3));
        }
      }
    if (pass == 1) {
      const int before = lm.triangleCount();
      for (const auto& [a, b, tt] : splits) {
        const int m = lm.splitEdge(a, b, tt);
        side[m] = 0;
        // An earlier cut's edge split (it should not be: the cuts meet only at the hub) stays a cut.
        if (constrained.erase(edgeKey(a, b))) constrained.insert(edgeKey(a, m)), constrained.insert(edgeKey(m, b));
      }
      for (int t = before; t < lm.triangleCount(); ++t) tris.push_back(t);
    }
  }
  // The cut: the shortest path from p to q over the vertices on the line.
  std::unordered_map<int, std::vector<int>> next;
  for (int t : tris)
    for (int k = 0; k < 3; ++k) {
      const int a = lm.mesh().triangles[t][k], b = lm.mesh().triangles[t][(k + 1) % 3];
      if (side[a] == 0 && side[b] == 0) next[a].push_back(b), next[b].push_back(a);
    }
  std::unordered_map<int, double> dist;
  std::unordered_map<int, int> prev;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  dist[p] = 0;
  heap.push({0, p});
  while (!heap.empty()) {
    auto [dd, v] = heap.top();
    heap.pop();
    if (dd > dist[v]) continue;
    if (v == q) break;
    for (int w : next[v]) {
      const double lw = lambda(w);
      if (lw < -0.05 || lw > 1.05 || (w != q && fixed.count(w))) continue;
      const double nd = dd + (uv[w] - uv[v]).norm();
      auto it = dist.find(w);
      if (it == dist.end() || nd < it->second) {
        dist[w] = nd;
        prev[w] = v;
        heap.push({nd, w});
      }
    }
  }
  if (!dist.count(q)) {
    double reached = 0;
    int zeros = 0;
    for (const auto& [v, sd] : side) zeros += sd == 0;
    for (const auto& [v, dd] : dist) reached = std::max(reached, lambda(v));
    return Status::fail("a cut across a face did not connect its ends (" + std::to_string(zeros) +
                        " vertices on it, reached " + std::to_string(reached) + " of its length, from " +
                        std::to_string(p) + " to " + std::to_string(q) + ")");
  }
  if (path) path->assign(1, q);
  for (int v = q; v != p; v = prev[v]) {
    constrained.insert(edgeKey(v, prev[v])), fixed.insert(v);
    if (path) path->push_back(prev[v]);
  }
  fixed.insert(p);
  return Status::ok();
}

}  // namespace

Result<QuadLayout> buildQuadLayout(LayoutMesh& lm, const GyralFaces& gf) {
  Layouter L(lm);
  L.faces_ = static_cast<int>(gf.gyrusOfFace.size());
  L.gyrusOfFace_ = gf.gyrusOfFace;
  lm.labels() = gf.faceOfTriangle;
  L.findJunctions();
  if (Status s = L.buildChains(); !s) return Result<QuadLayout>::failFrom(s);

  // Reflex points on digons' outer borders become corners (see markReflexBorderCorners).
  if (L.markReflexBorderCorners() > 0)
    if (Status s = L.buildChains(); !s) return Result<QuadLayout>::failFrom(s);
  auto reflexCornerOf = [&](int f) {  // the reflex corner of a triangular face, or -1
    if (L.cycles_[f].size() != 3) return -1;
    for (int c : L.cycles_[f]) {
      const Chain& ch = L.chains_[std::abs(c) - 1];
      const int start = c > 0 ? ch.v.front() : ch.v.back();
      if (L.reflex_.count(start)) return start;
    }
    return -1;
  };
  std::vector<int> reflexOfFace(L.faces_);  // before the midpoints become nodes
  for (int f = 0; f < L.faces_; ++f) reflexOfFace[f] = reflexCornerOf(f);

  // Split plan, as a level per chain (1: at its middle, 2: at its quarters too): every chain of a face
  // that is not a quadrilateral at its middle, and the side facing a reflex corner at its quarters (the
  // cut from the corner ends at its middle and each half's centre cuts to its quarter); a split on one
  // side of a quadrilateral goes on to the opposite side at the same level.
  std::vector<int> level(L.chains_.size(), 0);
  for (int f = 0; f < L.faces_; ++f) {
    if (L.cycles_[f].size() == 4) continue;
    const int r = reflexOfFace[f];
    for (int c : L.cycles_[f]) {
      const Chain& ch = L.chains_[std::abs(c) - 1];
      const bool facesReflex = r >= 0 && ch.v.front() != r && ch.v.back() != r;
      level[std::abs(c) - 1] = std::max(level[std::abs(c) - 1], facesReflex ? 2 : 1);
    }
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (int f = 0; f < L.faces_; ++f) {
      if (L.cycles_[f].size() != 4) continue;
      for (int k = 0; k < 4; ++k) {
        const int a = std::abs(L.cycles_[f][k]) - 1, b = std::abs(L.cycles_[f][(k + 2) % 4]) - 1;
        if (level[a] > level[b]) level[b] = level[a], changed = true;
      }
    }
  }
  for (size_t c = 0; c < L.chains_.size(); ++c)
    if (level[c] == 1) L.markAlong(L.chains_[c].v, {0.5}, LayoutNodeKind::Midpoint);
    else if (level[c] == 2) L.markAlong(L.chains_[c].v, {0.25, 0.5, 0.75}, LayoutNodeKind::Midpoint);
  if (Status s = L.buildChains(); !s) return Result<QuadLayout>::failFrom(s);

  QuadLayout out;
  out.faces = L.faces_;
  std::vector<std::vector<int>> faceTris(L.faces_);
  for (int t = 0; t < lm.triangleCount(); ++t)
    if (lm.labels()[t] >= 0) faceTris[lm.labels()[t]].push_back(t);

  // The map of the face being cut, carried to the vertices the cuts make.
  std::vector<Eigen::Vector2d> uv(lm.vertexCount(), Eigen::Vector2d::Zero());
  struct Carry {
    std::vector<Eigen::Vector2d>* uv;
  } carry{&uv};
  lm.setVertexHook(
      [](void* ctx, int v, const int* from, const double* w, int n) {
        auto& uv = *static_cast<Carry*>(ctx)->uv;
        Eigen::Vector2d p = Eigen::Vector2d::Zero();
        for (int i = 0; i < n; ++i) p += w[i] * uv[from[i]];
        if (static_cast<int>(uv.size()) <= v) uv.resize(v + 1);
        uv[v] = p;
      },
      &carry);
  std::unordered_set<std::uint64_t> constrained;
  for (int f = 0; f < L.faces_; ++f) {
    const std::string where = "face " + std::to_string(f) + " (gyrus " + std::to_string(gf.gyrusOfFace[f]) + ")";
    // The face's border loop, its corners and the midpoints on each side (side k: corner k to k + 1).
    std::vector<int> loop;
    for (int c : L.cycles_[f]) {
      const auto& v = L.chains_[std::abs(c) - 1].v;
      if (c > 0) loop.insert(loop.end(), v.begin(), v.end() - 1);
      else loop.insert(loop.end(), v.rbegin(), v.rend() - 1);
    }
    std::vector<int> cornerAt, midpoints;
    for (int i = 0; i < static_cast<int>(loop.size()); ++i) {
      const LayoutNodeKind k = L.nodeKind_[loop[i]];
      if (k == LayoutNodeKind::Midpoint) midpoints.push_back(loop[i]);
      else if (k != LayoutNodeKind::None) cornerAt.push_back(i);
    }
    // A face of 4 nodes with no side split is one element; a two-node face (a digon) with both sides split
    // is one too, cornered at its two nodes and the two midpoints (no cut, no valence-2 centre).
    if (midpoints.empty() || (midpoints.size() == 2 && cornerAt.size() == 2)) continue;
    const int n = static_cast<int>(cornerAt.size());
    std::vector<std::vector<int>> onSide(n);
    const int loopSize = static_cast<int>(loop.size());
    for (int j = 0, k = 0; j < loopSize; ++j) {
      const int i = (cornerAt[0] + j) % loopSize;
      if (k + 1 < n && i == cornerAt[k + 1]) ++k;
      if (L.nodeKind_[loop[i]] == LayoutNodeKind::Midpoint) onSide[k].push_back(loop[i]);
    }
    ++out.splitFaces;
    std::unordered_map<int, Eigen::Vector2d> map;
    if (Status s = parameterizeOnPolygon(lm.mesh(), faceTris[f], loop, cornerAt, map); !s)
      return Result<QuadLayout>::fail(where + ": " + s.message());
    uv.resize(lm.vertexCount());
    for (const auto& [v, p] : map) uv[v] = p;
    double h = 0;
    int edges = 0;
    for (int t : faceTris[f])
      for (int k = 0; k < 3; ++k, ++edges)
        h += (uv[lm.mesh().triangles[t][k]] - uv[lm.mesh().triangles[t][(k + 1) % 3]]).norm();
    h /= std::max(1, edges);
    std::unordered_set<int> fixed(loop.begin(), loop.end());
    auto cut = [&](int p, int q, const Eigen::Vector2d& hub, double hubRadius, std::vector<int>* path = nullptr) {
      ++out.cuts;
      Status s = cutSegment(lm, uv, faceTris[f], p, q, constrained, h, fixed, hub, hubRadius, path);
      return s ? s : Status::fail(where + ": " + s.message());
    };
    // A vertex at map point c: a vertex of the face within a fifth of an edge, else inserted.
    auto vertexAt = [&](const Eigen::Vector2d& c0) {
      for (int t : faceTris[f]) {
        const auto& tr = lm.mesh().triangles[t];
        const Eigen::Vector2d a = uv[tr[0]], b = uv[tr[1]], c = uv[tr[2]];
        const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
        if (!(area > 0)) continue;
        auto cross = [](const Eigen::Vector2d& x, const Eigen::Vector2d& y, const Eigen::Vector2d& z) {
          return (y - x).x() * (z - x).y() - (y - x).y() * (z - x).x();
        };
        Eigen::Vector3d w(cross(b, c, c0) / area, cross(c, a, c0) / area, cross(a, b, c0) / area);
        if (w.minCoeff() < -1e-12) continue;
        int big;
        w.maxCoeff(&big);
        int small;
        w.minCoeff(&small);
        const int before = lm.triangleCount();
        int v;
        if (w[big] > 0.8 && !fixed.count(tr[big])) {
          v = tr[big];
        } else if (w[small] < 0.1) {
          const int a0 = tr[(small + 1) % 3], b0 = tr[(small + 2) % 3];
          if (fixed.count(a0) && fixed.count(b0)) {  // maybe a side or a cut: not split
            v = lm.splitTriangle(t, w.cwiseMax(1e-3) / w.cwiseMax(1e-3).sum());
          } else {
            v = lm.splitEdge(a0, b0, w[(small + 2) % 3] / (w[(small + 1) % 3] + w[(small + 2) % 3]));
          }
        } else {
          v = lm.splitTriangle(t, w);
        }
        for (int u = before; u < lm.triangleCount(); ++u) faceTris[f].push_back(u);
        L.growNodeKinds();
        L.nodeKind_[v] = LayoutNodeKind::Centre;
        return v;
      }
      return -1;
    };
    // Cuts from a centre (a new node at map point c) to each of `ends`.
    auto star = [&](const Eigen::Vector2d& c, const std::vector<int>& ends) {
      const int centre = vertexAt(c);
      if (centre < 0) return Status::fail(where + ": its centre is not in its map");
      for (int m : ends)
        if (Status s = cut(centre, m, uv[centre], 3 * h); !s) return s;
      return Status::ok();
    };
    auto uneven = [&]() {
      std::string counts;
      for (const auto& side : onSide) counts += (counts.empty() ? "" : ", ") + std::to_string(side.size());
      return Result<QuadLayout>::fail(where + ": its sides are split unevenly (" + counts +
                                      " points per side), which the layout cannot cut into quadrilaterals");
    };
    const int r = reflexOfFace[f];
    if (n == 4 && onSide[0].size() == onSide[2].size() && onSide[1].size() == onSide[3].size() &&
        (onSide[0].empty() || onSide[1].empty())) {
      // Parallel chords: the i-th point of side k to the matching one of side k + 2 (which runs backwards).
      const int k = onSide[0].empty() ? 1 : 0;
      const auto &a = onSide[k], &b = onSide[k + 2];
      for (size_t i = 0; i < a.size(); ++i)
        if (Status s = cut(a[i], b[b.size() - 1 - i], Eigen::Vector2d::Zero(), 0); !s)
          return Result<QuadLayout>::failFrom(s);
    } else if (r >= 0) {
      // The triangle with a reflex corner R: a cut from R to the middle M of the opposite side, a node at
      // the cut's middle, and each half cut into three quadrilaterals about its centre, as a triangle is.
      int kr = 0;
      while (loop[cornerAt[kr]] != r) ++kr;
      const auto &after = onSide[kr], &opposite = onSide[(kr + 1) % 3], &before = onSide[(kr + 2) % 3];
      if (after.size() != 1 || before.size() != 1 || opposite.size() != 3) return uneven();
      const int m = opposite[1];
      std::vector<int> path;  // m ... r
      if (Status s = cut(r, m, Eigen::Vector2d::Zero(), 0, &path); !s) return Result<QuadLayout>::failFrom(s);
      std::vector<double> arc(path.size(), 0);
      for (size_t i = 1; i < path.size(); ++i) arc[i] = arc[i - 1] + (uv[path[i]] - uv[path[i - 1]]).norm();
      int middle = -1;
      for (size_t i = 0; i + 1 < path.size() && middle < 0; ++i) {
        if (arc[i + 1] < 0.5 * arc.back()) continue;
        const int a = path[i], b = path[i + 1];
        const double t = (0.5 * arc.back() - arc[i]) / std::max(1e-300, arc[i + 1] - arc[i]);
        if (t < 0.25 && i > 0) middle = a;
        else if (t > 0.75 && i + 2 < path.size()) middle = b;
        else {
          const int trianglesBefore = lm.triangleCount();
          middle = lm.splitEdge(a, b, std::clamp(t, 0.05, 0.95));
          for (int u = trianglesBefore; u < lm.triangleCount(); ++u) faceTris[f].push_back(u);
          constrained.erase(edgeKey(a, b));
          constrained.insert(edgeKey(a, middle));
          constrained.insert(edgeKey(middle, b));
          fixed.insert(middle);
        }
      }
      if (middle < 0) return Result<QuadLayout>::fail(where + ": the cut from its reflex corner has no middle");
      L.growNodeKinds();
      L.nodeKind_[middle] = LayoutNodeKind::Centre;
      const Eigen::Vector2d R = uv[r], M = uv[m];
      const Eigen::Vector2d next = uv[loop[cornerAt[(kr + 1) % 3]]], prev = uv[loop[cornerAt[(kr + 2) % 3]]];
      if (Status s = star((R + next + M) / 3, {after[0], opposite[0], middle}); !s)
        return Result<QuadLayout>::failFrom(s);
      if (Status s = star((R + M + prev) / 3, {opposite[2], before[0], middle}); !s)
        return Result<QuadLayout>::failFrom(s);
    } else {
      // Any other face about its centre, as a Catmull-Clark step: one midpoint per side.
      for (const auto& side : onSide)
        if (side.size() != 1) return uneven();
      if (Status s = star(Eigen::Vector2d::Zero(), midpoints); !s) return Result<QuadLayout>::failFrom(s);
    }
  }
  lm.setVertexHook(nullptr, nullptr);
  L.growNodeKinds();

  // Macro elements: the faces' pieces between the cuts.
  const TriangleMesh& mesh = lm.mesh();
  const auto& labels = lm.labels();
  std::vector<int> me(mesh.triangles.size(), -1);
  int count = 0;
  std::vector<int> stack;
  for (int seed = 0; seed < static_cast<int>(mesh.triangles.size()); ++seed) {
    if (labels[seed] < 0 || me[seed] >= 0) continue;
    me[seed] = count;
    stack = {seed};
    LayoutElement e;
    e.face = labels[seed];
    e.gyrus = gf.gyrusOfFace[e.face];
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      e.triangles.push_back(t);
      for (int k = 0; k < 3; ++k) {
        const int a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
        if (constrained.count(edgeKey(a, b))) continue;
        const int u = lm.triangleOf(b, a);
        if (u < 0 || me[u] >= 0 || labels[u] != labels[t]) continue;
        me[u] = count;
        stack.push_back(u);
      }
    }
    out.elements.push_back(std::move(e));
    ++count;
  }
  // Corners and sides.
  for (int id = 0; id < count; ++id) {
    LayoutElement& e = out.elements[id];
    std::unordered_map<int, int> next;
    for (int t : e.triangles)
      for (int k = 0; k < 3; ++k) {
        const int a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
        const int u = lm.triangleOf(b, a);
        if (u >= 0 && me[u] == id) continue;
        if (next.count(a))
          return Result<QuadLayout>::fail("macro element of gyrus " + std::to_string(e.gyrus) +
                                          " is pinched at vertex " + std::to_string(a));
        next[a] = b;
      }
    std::vector<int> loop;
    const int start = next.begin()->first;
    for (int v = start;;) {
      loop.push_back(v);
      v = next[v];
      if (v == start || loop.size() > next.size()) break;
    }
    if (loop.size() != next.size())
      return Result<QuadLayout>::fail("macro element of gyrus " + std::to_string(e.gyrus) + " has a hole");
    std::vector<int> at;
    for (int i = 0; i < static_cast<int>(loop.size()); ++i)
      if (L.nodeKind_[loop[i]] != LayoutNodeKind::None) at.push_back(i);
    if (at.size() != 4) {
      if (at.size() > 4) out.tJunctions += static_cast<int>(at.size()) - 4;
      return Result<QuadLayout>::fail("gyrus " + std::to_string(e.gyrus) + ": a macro element with " +
                                      std::to_string(at.size()) + " corners (" +
                                      std::to_string(std::max<int>(0, at.size() - 4)) +
                                      " T-junctions) at vertex " + std::to_string(loop[at.empty() ? 0 : at[0]]) +
                                      " (face " + std::to_string(e.face) + ", " +
                                      std::to_string(L.cycles_[e.face].size()) + " sides)");
    }
    // Corner 0: a junction of the face graph before a node the layout made; then the lower vertex id.
    int first = 0;
    for (int k = 1; k < 4; ++k) {
      const int a = loop[at[k]], b = loop[at[first]];
      if (L.nodeKind_[a] > L.nodeKind_[b] || (L.nodeKind_[a] == L.nodeKind_[b] && a < b)) first = k;
    }
    for (int k = 0; k < 4; ++k) {
      const int i0 = at[(first + k) % 4], i1 = at[(first + k + 1) % 4];
      e.corners[k] = loop[i0];
      auto& side = e.sides[k];
      for (int i = i0;; i = (i + 1) % static_cast<int>(loop.size())) {
        side.push_back(loop[i]);
        if (i == i1 && side.size() > 1) break;
      }
    }
  }
  // An interior edge joining two vertices of one side would leave its ear flat on the square's side (the
  // square map refuses it): split at its middle, inside the element.
  for (int id = 0; id < count; ++id) {
    LayoutElement& e = out.elements[id];
    std::unordered_map<int, int> sidesOf;
    for (int k = 0; k < 4; ++k)
      for (int v : e.sides[k]) sidesOf[v] |= 1 << k;
    std::vector<std::pair<int, int>> ears;
    for (int t : e.triangles)
      for (int k = 0; k < 3; ++k) {
        const int a = lm.mesh().triangles[t][k], b = lm.mesh().triangles[t][(k + 1) % 3];
        if (a > b) continue;
        auto ia = sidesOf.find(a), ib = sidesOf.find(b);
        if (ia == sidesOf.end() || ib == sidesOf.end() || !(ia->second & ib->second)) continue;
        const int u = lm.triangleOf(b, a);
        if (u >= 0 && me[u] == id) ears.emplace_back(a, b);
      }
    for (const auto& [a, b] : ears) {
      const int before = lm.triangleCount();
      lm.splitEdge(a, b, 0.5);
      for (int t = before; t < lm.triangleCount(); ++t) {
        me.push_back(id);
        e.triangles.push_back(t);
      }
    }
  }
  L.growNodeKinds();

  // Neighbours: the element across each side, the same along the whole side.
  for (int id = 0; id < count; ++id) {
    LayoutElement& e = out.elements[id];
    for (int k = 0; k < 4; ++k) {
      const auto& side = e.sides[k];
      const int u = lm.triangleOf(side[1], side[0]);
      const int across = u < 0 ? -1 : me[u];
      for (size_t i = 1; i + 1 < side.size(); ++i) {
        const int w = lm.triangleOf(side[i + 1], side[i]);
        if ((w < 0 ? -1 : me[w]) != across) ++out.tJunctions;
      }
      e.neighbour[k] = across;
    }
  }
  for (int id = 0; id < count; ++id) {
    LayoutElement& e = out.elements[id];
    for (int k = 0; k < 4; ++k) {
      if (e.neighbour[k] < 0) continue;
      const LayoutElement& o = out.elements[e.neighbour[k]];
      for (int j = 0; j < 4; ++j)
        if (o.neighbour[j] == id && o.corners[j] == e.corners[(k + 1) % 4] && o.corners[(j + 1) % 4] == e.corners[k])
          e.neighbourSide[k] = j;
      if (e.neighbourSide[k] < 0) ++out.tJunctions;
    }
  }
  out.elementOfTriangle = std::move(me);
  out.nodeKind = L.nodeKind_;
  if (out.tJunctions > 0)
    return Result<QuadLayout>::fail(std::to_string(out.tJunctions) + " T-junctions left in the layout");
  return out;
}

}  // namespace bf
