// Marching triangles for the zero set of a per-vertex field
// (level_set_polylines.h).
#include "anatomy/level_set_polylines.h"

#include <algorithm>
#include <unordered_map>

namespace bf {

std::vector<LevelSetChain> levelSetPolylines(const TriangleMesh& mesh, const std::vector<double>& value) {
  auto positive = [&](int v) { return value[v] >= 0; };
  auto key = [](int a, int b) { return (static_cast<long long>(std::min(a, b)) << 32) | std::max(a, b); };
  // One node per crossed edge; a node joins the (at most two) triangles of its edge.
  std::unordered_map<long long, int> nodeOf;
  std::vector<SurfacePoint> nodes;
  std::vector<std::array<int, 2>> links;
  std::vector<int> triangleCount;  // triangles of the mesh using the node's edge
  auto node = [&](int a, int b) {
    auto [it, fresh] = nodeOf.emplace(key(a, b), static_cast<int>(nodes.size()));
    if (fresh) {
      const int lo = std::min(a, b), hi = std::max(a, b);
      const double t = value[lo] / (value[lo] - value[hi]);
      nodes.push_back({lo, hi, std::clamp(t, 0.0, 1.0)});
      links.push_back({-1, -1});
      triangleCount.push_back(0);
    }
    return it->second;
  };
  auto link = [&](int x, int y) {
    for (int* s : {&links[x][0], &links[x][1]})
      if (*s < 0) {
        *s = y;
        return;
      }
  };
  // Border edges are found by counting every edge's triangles among the crossed ones.
  std::unordered_map<long long, int> edgeTriangles;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (positive(a) != positive(b)) ++edgeTriangles[key(a, b)];
    }
  for (const auto& t : mesh.triangles) {
    int crossed[2], c = 0;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (positive(a) != positive(b)) crossed[c++] = node(a, b);
    }
    if (c != 2) continue;
    link(crossed[0], crossed[1]);
    link(crossed[1], crossed[0]);
  }
  const int n = static_cast<int>(nodes.size());
  auto onBorder = [&](int x) { return edgeTriangles[key(nodes[x].a, nodes[x].b)] == 1; };
  std::vector<char> used(n, 0);
  std::vector<LevelSetChain> chains;
  auto walk = [&](int start, LevelSetChain& chain) {
    int prev = -1, cur = start;
    while (cur >= 0 && !used[cur]) {
      used[cur] = 1;
      chain.points.push_back(nodes[cur]);
      const int nxt = links[cur][0] != prev && links[cur][0] >= 0 && !used[links[cur][0]] ? links[cur][0]
                      : links[cur][1] >= 0 && !used[links[cur][1]]                      ? links[cur][1]
                                                                                          : -1;
      if (nxt < 0 && (links[cur][0] == start || links[cur][1] == start) && chain.points.size() > 2)
        chain.closed = true;
      prev = cur;
      cur = nxt;
    }
  };
  // Open chains first, from an end (a node with one link).
  for (int x = 0; x < n; ++x) {
    if (used[x] || (links[x][0] >= 0 && links[x][1] >= 0)) continue;
    LevelSetChain chain;
    walk(x, chain);
    chain.startOnBorder = onBorder(x);
    const SurfacePoint& last = chain.points.back();
    chain.endOnBorder = edgeTriangles[key(last.a, last.b)] == 1;
    chains.push_back(std::move(chain));
  }
  for (int x = 0; x < n; ++x) {
    if (used[x]) continue;
    LevelSetChain chain;
    walk(x, chain);
    chains.push_back(std::move(chain));
  }
  return chains;
}

}  // namespace bf
