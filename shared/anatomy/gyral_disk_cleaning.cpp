// Gyri made disks by merging fragments and filling holes; see gyral_disk_cleaning.h.
#include "anatomy/gyral_disk_cleaning.h"

#include <algorithm>
#include <cstdint>
#include <map>
#include <unordered_map>

#include "core/union_find.h"

namespace bf {
namespace {

// Connected components of the vertex graph restricted to equal labels (`same`) or to a predicate.
struct Components {
  std::vector<int> of;  // per vertex, component id (-1 where not included)
  std::vector<int> label;
  std::vector<double> area;
};

template <class Include, class Joined>
Components components(const MeshAdjacency& adjacency, const std::vector<double>& vertexArea, const std::vector<int>& labels,
                      Include include, Joined joined) {
  const int n = static_cast<int>(labels.size());
  Components c;
  c.of.assign(n, -1);
  std::vector<int> stack;
  for (int s = 0; s < n; ++s) {
    if (c.of[s] >= 0 || !include(s)) continue;
    const int id = static_cast<int>(c.label.size());
    c.label.push_back(labels[s]);
    c.area.push_back(0);
    c.of[s] = id;
    stack.assign(1, s);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      c.area[id] += vertexArea[v];
      for (const int* u = adjacency.neighboursBegin(v); u != adjacency.neighboursEnd(v); ++u)
        if (c.of[*u] < 0 && include(*u) && joined(v, *u)) {
          c.of[*u] = id;
          stack.push_back(*u);
        }
    }
  }
  return c;
}

Components labelComponents(const MeshAdjacency& adjacency, const std::vector<double>& vertexArea,
                           const std::vector<int>& labels) {
  return components(
      adjacency, vertexArea, labels, [](int) { return true; },
      [&](int a, int b) { return labels[a] == labels[b]; });
}

// Merge every fragment into the label it shares the most edges with.  Returns the number merged.
int mergeFragments(const MeshAdjacency& adjacency, const std::vector<double>& vertexArea, std::vector<int>& labels,
                   double minExcludedAreaMm2, int& relabelled) {
  const Components c = labelComponents(adjacency, vertexArea, labels);
  std::map<int, int> largest;  // label -> its largest component
  for (int id = 0; id < static_cast<int>(c.label.size()); ++id) {
    auto it = largest.find(c.label[id]);
    if (it == largest.end() || c.area[id] > c.area[it->second]) largest[c.label[id]] = id;
  }
  std::vector<char> fragment(c.label.size(), 0);
  for (int id = 0; id < static_cast<int>(c.label.size()); ++id) {
    if (c.label[id] > 0) fragment[id] = largest[c.label[id]] != id;
    else fragment[id] = c.area[id] < minExcludedAreaMm2;
  }
  // Votes per fragment: the labels across its boundary edges (from the labels before this pass), from the
  // components that stay, where there are any: two touching fragments voting for each other would swap labels
  // every pass and never merge.
  std::vector<std::map<int, int>> votes(c.label.size()), fragmentVotes(c.label.size());
  const int n = static_cast<int>(labels.size());
  for (int v = 0; v < n; ++v) {
    const int id = c.of[v];
    if (!fragment[id]) continue;
    for (const int* u = adjacency.neighboursBegin(v); u != adjacency.neighboursEnd(v); ++u)
      if (labels[*u] != labels[v]) ++(fragment[c.of[*u]] ? fragmentVotes : votes)[id][labels[*u]];
  }
  for (size_t id = 0; id < c.label.size(); ++id)
    if (votes[id].empty()) votes[id].swap(fragmentVotes[id]);
  std::vector<int> target(c.label.size(), -1);
  int merged = 0;
  for (size_t id = 0; id < c.label.size(); ++id) {
    if (!fragment[id] || votes[id].empty()) continue;  // a label alone on a whole component stays
    int best = -1, bestVotes = -1;
    for (const auto& [label, count] : votes[id])
      if (count > bestVotes) best = label, bestVotes = count;
    target[id] = best;
    ++merged;
  }
  for (int v = 0; v < n; ++v)
    if (target[c.of[v]] >= 0) {
      labels[v] = target[c.of[v]];
      ++relabelled;
    }
  return merged;
}

// The number of closed curves separating the region of label g from the rest: each triangle with vertices in
// and out of g has exactly two edges crossing, and links them; the curves are the components of those links.
// On a genus-0 surface a connected region has as many complement components as curves.  O(its perimeter).
int separatingCurves(const TriangleMesh& mesh, const MeshAdjacency& adjacency, const std::vector<int>& labels, int g,
                     const std::vector<int>& members) {
  std::unordered_map<std::uint64_t, int> node;
  auto nodeOf = [&](int a, int b) {
    const std::uint64_t key =
        (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
    return node.emplace(key, static_cast<int>(node.size())).first->second;
  };
  std::vector<std::pair<int, int>> links;
  for (int v : members) {
    if (labels[v] != g) continue;
    for (int i = adjacency.triangleOffsets[v]; i < adjacency.triangleOffsets[v + 1]; ++i) {
      const auto& t = mesh.triangles[adjacency.vertexTriangles[i]];
      bool mixed = false, first = true;
      for (int c = 0; c < 3; ++c) {
        if (labels[t[c]] != g) mixed = true;
        else if (t[c] < v) first = false;
      }
      if (!mixed || !first) continue;  // each mixed triangle once, at its lowest vertex in g
      int ends[2], k = 0;
      for (int c = 0; c < 3 && k < 2; ++c) {
        const int a = t[c], b = t[(c + 1) % 3];
        if ((labels[a] == g) != (labels[b] == g)) ends[k++] = nodeOf(a, b);
      }
      if (k == 2) links.push_back({ends[0], ends[1]});
    }
  }
  UnionFind curves(static_cast<int>(node.size()));
  int count = static_cast<int>(node.size());
  for (const auto& [a, b] : links)
    if (curves.unite(a, b)) --count;
  return count;
}

// Fill the holes of each gyrus in turn: complement components but the largest become the gyrus.
int fillHoles(const TriangleMesh& mesh, const MeshAdjacency& adjacency, const std::vector<double>& vertexArea,
              std::vector<int>& labels, int& relabelled) {
  int filled = 0;
  const int maxLabel = *std::max_element(labels.begin(), labels.end());
  std::vector<std::vector<int>> members(std::max(maxLabel, 0) + 1);
  for (size_t v = 0; v < labels.size(); ++v)
    if (labels[v] > 0) members[labels[v]].push_back(static_cast<int>(v));
  for (int g = 1; g <= maxLabel; ++g) {
    if (members[g].empty() || separatingCurves(mesh, adjacency, labels, g, members[g]) <= 1) continue;
    const Components c = components(
        adjacency, vertexArea, labels, [&](int v) { return labels[v] != g; }, [](int, int) { return true; });
    if (c.label.size() <= 1) continue;
    const int keep = static_cast<int>(std::max_element(c.area.begin(), c.area.end()) - c.area.begin());
    // A hole that holds the whole of another gyrus (Heschl's gyrus inside the superior temporal one, where the
    // fronts closed round it) is not filled, which would delete that gyrus: g is cut open instead, along the
    // shortest path of its vertices from the hole to the rest, given to the enclosed gyrus.
    std::map<int, int> total;
    for (int l : labels) ++total[l];
    std::vector<std::map<int, int>> inside(c.label.size());
    for (size_t v = 0; v < labels.size(); ++v)
      if (c.of[v] >= 0 && c.of[v] != keep) ++inside[c.of[v]][labels[v]];
    for (int id = 0; id < static_cast<int>(c.label.size()); ++id) {
      if (id == keep) continue;
      int whole = 0, wholeCount = 0;
      for (const auto& [l, k] : inside[id])
        if (l > 0 && k == total[l] && k > wholeCount) whole = l, wholeCount = k;
      if (whole == 0) {
        for (size_t v = 0; v < labels.size(); ++v)
          if (c.of[v] == id) labels[v] = g, ++relabelled;
        ++filled;
        continue;
      }
      // Breadth-first over g's vertices from those next to the hole to the first next to the kept complement.
      std::vector<int> from(labels.size(), -2), queue;
      auto touches = [&](int v, int component, int label) {
        for (const int* u = adjacency.neighboursBegin(v); u != adjacency.neighboursEnd(v); ++u)
          if (c.of[*u] == component && (label < 0 || labels[*u] == label)) return true;
        return false;
      };
      // From next to the enclosed gyrus itself, so that the path joins its region.
      for (int v : members[g])
        if (labels[v] == g && touches(v, id, whole)) from[v] = -1, queue.push_back(v);
      int end = -1;
      for (size_t head = 0; head < queue.size() && end < 0; ++head) {
        const int v = queue[head];
        if (touches(v, keep, -1)) end = v;
        for (const int* u = adjacency.neighboursBegin(v); u != adjacency.neighboursEnd(v) && end < 0; ++u)
          if (labels[*u] == g && from[*u] == -2) from[*u] = v, queue.push_back(*u);
      }
      if (end < 0) continue;  // g does not separate them after all (touching only at a vertex)
      for (int v = end; v >= 0; v = from[v]) labels[v] = whole, ++relabelled;
      ++filled;
    }
  }
  return filled;
}

}  // namespace

bool gyriAreDisks(const TriangleMesh& mesh, const MeshAdjacency& adjacency, const std::vector<int>& labels) {
  if (labels.empty()) return true;
  std::vector<double> unit(labels.size(), 1.0);
  const Components c = labelComponents(adjacency, unit, labels);
  std::map<int, int> count;
  for (int l : c.label)
    if (l > 0 && ++count[l] > 1) return false;
  std::vector<std::vector<int>> members(count.empty() ? 1 : count.rbegin()->first + 1);
  for (size_t v = 0; v < labels.size(); ++v)
    if (labels[v] > 0) members[labels[v]].push_back(static_cast<int>(v));
  for (const auto& [g, k] : count)
    if (separatingCurves(mesh, adjacency, labels, g, members[g]) > 1) return false;
  return true;
}

DiskCleaning makeGyriDisks(const TriangleMesh& mesh, const MeshAdjacency& adjacency, const std::vector<double>& vertexArea,
                           std::vector<int>& labels, double minExcludedAreaMm2) {
  DiskCleaning report;
  if (labels.empty()) {
    report.disks = true;
    return report;
  }
  const int maxLabel = *std::max_element(labels.begin(), labels.end());
  std::vector<char> before(std::max(maxLabel, 0) + 1, 0);
  for (int l : labels)
    if (l > 0) before[l] = 1;
  const std::vector<int> original = labels;
  for (report.rounds = 1; report.rounds <= 20; ++report.rounds) {
    const int merged = mergeFragments(adjacency, vertexArea, labels, minExcludedAreaMm2, report.verticesRelabelled);
    const int filled = fillHoles(mesh, adjacency, vertexArea, labels, report.verticesRelabelled);
    report.fragmentsMerged += merged;
    report.holesFilled += filled;
    if (merged == 0 && filled == 0) break;
  }
  // Labels that vanished, each with the label that now holds most of its vertices.
  std::vector<char> after(before.size(), 0);
  for (int l : labels)
    if (l > 0) after[l] = 1;
  for (size_t l = 1; l < before.size(); ++l) {
    if (!before[l] || after[l]) continue;
    std::map<int, int> into;
    for (size_t v = 0; v < labels.size(); ++v)
      if (original[v] == static_cast<int>(l)) ++into[labels[v]];
    int best = 0, bestCount = -1;
    for (const auto& [label, count] : into)
      if (count > bestCount) best = label, bestCount = count;
    report.swallowed.push_back({static_cast<int>(l), best});
  }
  report.disks = gyriAreDisks(mesh, adjacency, labels);
  return report;
}

}  // namespace bf
