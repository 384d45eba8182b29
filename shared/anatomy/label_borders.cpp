// Region borders as mid-edge polylines; see label_borders.h.
#include "anatomy/label_borders.h"

#include <algorithm>
#include <cstdint>
#include <map>
#include <unordered_map>

namespace bf {
namespace {

// Polyline nodes: an edge midpoint (key of the edge) or a triangle centroid (key with the top bit set).
std::uint64_t edgeNode(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}
std::uint64_t triangleNode(int t) { return (std::uint64_t(1) << 63) | static_cast<std::uint32_t>(t); }

struct PairGraph {
  std::unordered_map<std::uint64_t, int> index;
  std::vector<Eigen::Vector3d> position;
  std::vector<std::vector<int>> next;
  int node(std::uint64_t key, const Eigen::Vector3d& p) {
    auto [it, added] = index.emplace(key, static_cast<int>(position.size()));
    if (added) {
      position.push_back(p);
      next.emplace_back();
    }
    return it->second;
  }
  void link(int u, int v) {
    next[u].push_back(v);
    next[v].push_back(u);
  }
};

}  // namespace

std::vector<LabelBorder> labelBorders(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& positions,
                                      const std::vector<int>& labels, bool withExcluded) {
  std::map<std::pair<int, int>, PairGraph> graphs;
  auto wanted = [&](int x, int y) { return x != y && (withExcluded || (x > 0 && y > 0)); };
  auto mid = [&](int u, int v) { return 0.5 * (positions[u] + positions[v]); };
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const auto& tri = mesh.triangles[t];
    const int l[3] = {labels[tri[0]], labels[tri[1]], labels[tri[2]]};
    if (l[0] == l[1] && l[1] == l[2]) continue;
    if (l[0] != l[1] && l[1] != l[2] && l[0] != l[2]) {
      const Eigen::Vector3d centroid = (positions[tri[0]] + positions[tri[1]] + positions[tri[2]]) / 3.0;
      for (int e = 0; e < 3; ++e) {
        const int u = tri[e], v = tri[(e + 1) % 3];
        if (!wanted(labels[u], labels[v])) continue;
        PairGraph& g = graphs[{std::min(labels[u], labels[v]), std::max(labels[u], labels[v])}];
        g.link(g.node(edgeNode(u, v), mid(u, v)), g.node(triangleNode(t), centroid));
      }
      continue;
    }
    // Two labels: the two mixed edges are the ones at the odd vertex.
    int odd = 0;
    if (l[1] != l[0] && l[1] != l[2]) odd = 1;
    else if (l[2] != l[0] && l[2] != l[1]) odd = 2;
    const int o = tri[odd], p = tri[(odd + 1) % 3], q = tri[(odd + 2) % 3];
    if (!wanted(labels[o], labels[p])) continue;
    PairGraph& g = graphs[{std::min(labels[o], labels[p]), std::max(labels[o], labels[p])}];
    g.link(g.node(edgeNode(o, p), mid(o, p)), g.node(edgeNode(o, q), mid(o, q)));
  }

  std::vector<LabelBorder> borders;
  for (auto& entry : graphs) {
    // Named, not a structured binding: the lambdas below capture it (C++17 forbids capturing bindings).
    const std::pair<int, int>& pair = entry.first;
    PairGraph& g = entry.second;
    LabelBorder border;
    border.a = pair.first;
    border.b = pair.second;
    // Pieces: walk from every end (degree 1) first, then the closed loops.
    const int n = static_cast<int>(g.position.size());
    std::vector<char> used(n, 0);
    std::vector<Polyline3> pieces;
    auto walk = [&](int start) {
      Polyline3 piece;
      int prev = -1, cur = start;
      while (cur >= 0 && !used[cur]) {
        used[cur] = 1;
        piece.push_back(g.position[cur]);
        int nxt = -1;
        for (int w : g.next[cur])
          if (w != prev && !used[w]) {
            nxt = w;
            break;
          }
        // Close a loop back onto its start.
        if (nxt < 0)
          for (int w : g.next[cur])
            if (w == start && prev >= 0 && w != prev) piece.push_back(g.position[start]);
        prev = cur;
        cur = nxt;
      }
      if (piece.size() >= 2) pieces.push_back(std::move(piece));
    };
    for (int v = 0; v < n; ++v)
      if (!used[v] && g.next[v].size() == 1) walk(v);
    for (int v = 0; v < n; ++v)
      if (!used[v]) walk(v);
    auto length = [](const Polyline3& p) {
      double s = 0;
      for (size_t i = 1; i < p.size(); ++i) s += (p[i] - p[i - 1]).norm();
      return s;
    };
    std::stable_sort(pieces.begin(), pieces.end(),
                     [&](const Polyline3& x, const Polyline3& y) { return length(x) > length(y); });
    for (auto& piece : pieces) {
      border.pieceStarts.push_back(static_cast<int>(border.line.size()));
      border.lengthMm += length(piece);
      border.line.insert(border.line.end(), piece.begin(), piece.end());
    }
    borders.push_back(std::move(border));
  }
  // Border vertices per pair.
  std::map<std::pair<int, int>, size_t> at;
  for (size_t i = 0; i < borders.size(); ++i) at[{borders[i].a, borders[i].b}] = i;
  for (const auto& tri : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      const int u = tri[e], v = tri[(e + 1) % 3];
      if (!wanted(labels[u], labels[v])) continue;
      auto it = at.find({std::min(labels[u], labels[v]), std::max(labels[u], labels[v])});
      if (it == at.end()) continue;
      borders[it->second].vertices.push_back(u);
      borders[it->second].vertices.push_back(v);
    }
  for (auto& b : borders) {
    std::sort(b.vertices.begin(), b.vertices.end());
    b.vertices.erase(std::unique(b.vertices.begin(), b.vertices.end()), b.vertices.end());
  }
  return borders;
}

}  // namespace bf
