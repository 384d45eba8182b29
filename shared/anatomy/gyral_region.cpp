// Cutting one labelled gyrus out of a surface (gyral_region.h).
#include "anatomy/gyral_region.h"

#include <algorithm>
#include <numeric>
#include <string>
#include <unordered_map>

namespace bf {

namespace {

int findRoot(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

namespace {

// The piece and its border loops for the vertex set `inGyrus`.
template <class InGyrus>
Result<GyralRegion> regionOf(const TriangleMesh& mesh, const MeshAdjacency& adjacency, const std::vector<int>& seeds,
                             const InGyrus& inGyrus, const std::string& name,
                             std::vector<std::vector<int>>* holeLoops);

}  // namespace

Result<GyralRegion> gyralRegion(const TriangleMesh& mesh, const MeshAdjacency& adjacency,
                                const std::vector<int>& labels, int gyrus) {
  const std::string name = "gyrus " + std::to_string(gyrus);
  if (labels.size() != mesh.vertices.size())
    return Result<GyralRegion>::fail(name + ": " + std::to_string(labels.size()) + " labels for " +
                                     std::to_string(mesh.vertices.size()) + " vertices");
  std::vector<int> seeds;
  for (int v = 0; v < static_cast<int>(labels.size()); ++v)
    if (labels[v] == gyrus) seeds.push_back(v);
  std::vector<std::vector<int>> holes;
  Result<GyralRegion> region =
      regionOf(mesh, adjacency, seeds, [&](int v) { return labels[v] == gyrus; }, name, &holes);
  if (!region || holes.empty()) return region;
  // Islands of other labels inside the gyrus would cut its crest into
  // pieces; the lines are traced over them.  An island is what a search
  // through non-gyrus vertices from a hole's border reaches before it grows
  // larger than the gyrus (the outside is larger).
  std::unordered_map<int, char> island;
  const size_t cap = region->toGlobal.size();
  for (const auto& loop : holes) {
    std::vector<int> found, stack;
    std::unordered_map<int, char> seen;
    for (int local : loop) {
      const int v = region->toGlobal[local];
      for (const int* w = adjacency.neighboursBegin(v); w != adjacency.neighboursEnd(v); ++w)
        if (labels[*w] != gyrus && !island.count(*w) && seen.emplace(*w, 1).second) stack.push_back(*w);
    }
    bool bounded = true;
    while (!stack.empty() && bounded) {
      const int v = stack.back();
      stack.pop_back();
      found.push_back(v);
      if (found.size() > cap) bounded = false;
      for (const int* w = adjacency.neighboursBegin(v); w != adjacency.neighboursEnd(v); ++w)
        if (labels[*w] != gyrus && !island.count(*w) && seen.emplace(*w, 1).second) stack.push_back(*w);
    }
    if (bounded)
      for (int v : found) island[v] = 1;
  }
  if (island.empty()) return region;
  for (const auto& kv : island) seeds.push_back(kv.first);
  std::sort(seeds.begin(), seeds.end());
  const int filled = static_cast<int>(island.size());
  Result<GyralRegion> whole = regionOf(
      mesh, adjacency, seeds, [&](int v) { return labels[v] == gyrus || island.count(v) > 0; }, name, nullptr);
  if (whole) whole->islandVertices = filled;
  return whole;
}

namespace {

template <class InGyrus>
Result<GyralRegion> regionOf(const TriangleMesh& mesh, const MeshAdjacency& adjacency, const std::vector<int>& seeds,
                             const InGyrus& inGyrus, const std::string& name,
                             std::vector<std::vector<int>>* holeLoops) {
  // A triangle is collected once, from its smallest vertex.
  std::vector<std::array<int, 3>> tris;
  for (int v : seeds) {
    for (int k = adjacency.triangleOffsets[v]; k < adjacency.triangleOffsets[v + 1]; ++k) {
      const auto& t = mesh.triangles[adjacency.vertexTriangles[k]];
      if (std::min({t[0], t[1], t[2]}) != v) continue;
      if (inGyrus(t[0]) && inGyrus(t[1]) && inGyrus(t[2])) tris.push_back(t);
    }
  }
  if (tris.empty()) return Result<GyralRegion>::fail(name + ": no triangle has all three vertices in the gyrus");

  // Largest piece joined through edges (vertex contacts do not join: they
  // would make the border pinch).
  const int nt = static_cast<int>(tris.size());
  std::vector<int> parent(nt);
  std::iota(parent.begin(), parent.end(), 0);
  std::unordered_map<long long, int> edgeOwner;
  edgeOwner.reserve(nt * 3);
  auto key = [](int a, int b) { return (static_cast<long long>(std::min(a, b)) << 32) | std::max(a, b); };
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      auto [it, fresh] = edgeOwner.emplace(key(tris[t][k], tris[t][(k + 1) % 3]), t);
      if (!fresh) parent[findRoot(parent, t)] = findRoot(parent, it->second);
    }
  std::vector<int> size(nt, 0);
  for (int t = 0; t < nt; ++t) ++size[findRoot(parent, t)];
  const int biggest = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());

  GyralRegion region;
  std::unordered_map<int, int> toLocal;
  for (int t = 0; t < nt; ++t) {
    if (findRoot(parent, t) != biggest) continue;
    std::array<int, 3> local;
    for (int k = 0; k < 3; ++k) {
      auto [it, fresh] = toLocal.emplace(tris[t][k], static_cast<int>(region.toGlobal.size()));
      if (fresh) {
        region.toGlobal.push_back(tris[t][k]);
        region.mesh.vertices.push_back(mesh.vertices[tris[t][k]]);
      }
      local[k] = it->second;
    }
    region.mesh.triangles.push_back(local);
  }

  // Border half-edges: a -> b of a triangle with no b -> a.  Following them
  // head to tail walks each loop with the interior on the left.
  std::unordered_map<long long, int> halfEdges;
  auto directed = [](int a, int b) { return (static_cast<long long>(a) << 32) | b; };
  for (const auto& t : region.mesh.triangles)
    for (int k = 0; k < 3; ++k) halfEdges[directed(t[k], t[(k + 1) % 3])] = 1;
  const int n = static_cast<int>(region.toGlobal.size());
  std::vector<std::vector<int>> next(n);
  int borderEdges = 0;
  for (const auto& t : region.mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (!halfEdges.count(directed(b, a))) {
        next[a].push_back(b);
        ++borderEdges;
      }
    }
  if (borderEdges == 0) return Result<GyralRegion>::fail(name + ": the gyrus is a closed surface (no border)");
  // Where the border touches itself at a vertex (two triangles of the piece
  // meet there only), the vertex has two outgoing border edges; Hierholzer's
  // algorithm splices the sub-loops into one closed walk, so that a pinched
  // outer border stays one loop (visiting the vertex twice) instead of
  // falling apart into pieces that no side would own.
  std::vector<std::vector<int>> loops;
  for (int start = 0; start < n; ++start) {
    if (next[start].empty()) continue;
    std::vector<int> stack{start}, circuit;
    while (!stack.empty()) {
      const int v = stack.back();
      if (!next[v].empty()) {
        stack.push_back(next[v].back());
        next[v].pop_back();
      } else {
        circuit.push_back(v);
        stack.pop_back();
      }
    }
    std::reverse(circuit.begin(), circuit.end());
    circuit.pop_back();  // the walk ends where it started
    // Two vertices only: an interior edge between two triangles of opposite
    // orientation (a mesh that is not consistently oriented there), not a hole.
    if (circuit.size() >= 3) loops.push_back(std::move(circuit));
  }
  if (loops.empty()) return Result<GyralRegion>::fail(name + ": the gyrus is a closed surface (no border loop)");
  std::sort(loops.begin(), loops.end(), [](const auto& x, const auto& y) { return x.size() > y.size(); });
  region.border = std::move(loops.front());
  region.holeCount = static_cast<int>(loops.size()) - 1;
  if (holeLoops) holeLoops->assign(loops.begin() + 1, loops.end());
  return region;
}

}  // namespace

}  // namespace bf
