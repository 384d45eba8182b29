// Gyri on one surface: seeds, watershed, disks, fundus borders; see gyral_labelling.h.
#include "anatomy/gyral_labelling.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <set>

#include <Eigen/Geometry>

#include "anatomy/gyral_watershed.h"
#include "core/parallel.h"

namespace bf {
namespace {

// Edge-path distance from every vertex to the nearest vertex where the atlas label changes.
std::vector<double> distanceToAtlasBorder(const MeshAdjacency& adjacency, const std::vector<Eigen::Vector3d>& positions,
                                          const std::vector<int>& atlas) {
  const int n = static_cast<int>(atlas.size());
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (int v = 0; v < n; ++v)
    for (const int* u = adjacency.neighboursBegin(v); u != adjacency.neighboursEnd(v); ++u)
      if (atlas[*u] != atlas[v]) {
        dist[v] = 0;
        queue.push({0.0, v});
        break;
      }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[v]) continue;
    for (const int* u = adjacency.neighboursBegin(v); u != adjacency.neighboursEnd(v); ++u) {
      const double nd = d + (positions[*u] - positions[v]).norm();
      if (nd < dist[*u]) {
        dist[*u] = nd;
        queue.push({nd, *u});
      }
    }
  }
  return dist;
}

void measureBorders(const TriangleMesh& mesh, const MeshAdjacency& adjacency, const std::vector<Eigen::Vector3d>& positions,
                    const std::vector<double>& depth, const GyralLabellingOptions& options, GyralLabelling& out) {
  out.borders = labelBorders(mesh, positions, out.labels);
  out.verdicts.assign(out.borders.size(), {});
  // Borders are independent: each core takes the next one (their lengths differ a hundredfold).
  parallelForDynamic(out.borders.size(), [&](size_t i) {
    out.verdicts[i] = fundusVerdict(adjacency, positions, out.labels, depth, out.borders[i], options.fundus);
  });
}

}  // namespace

std::vector<double> vertexAreas(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& positions) {
  std::vector<double> area(positions.size(), 0.0);
  for (const auto& t : mesh.triangles) {
    const double a = 0.5 * (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]).norm();
    for (int c = 0; c < 3; ++c) area[t[c]] += a / 3.0;
  }
  return area;
}

GyralLabelling labelGyri(const TriangleMesh& mesh, const MeshAdjacency& adjacency,
                         const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& depth,
                         const std::vector<double>& vertexArea, const std::vector<int>& atlasLabels,
                         const GyralLabellingOptions& options) {
  GyralLabelling out;
  const int n = static_cast<int>(atlasLabels.size());

  // 1. Seeds: the atlas regions eroded; a region the erosion empties keeps its innermost vertices.
  const std::vector<double> inward = distanceToAtlasBorder(adjacency, positions, atlasLabels);
  std::vector<int> seeds(n, 0);
  std::map<int, std::pair<double, int>> innermost;  // label -> (distance, vertex)
  std::set<int> seeded;
  for (int v = 0; v < n; ++v) {
    const int l = atlasLabels[v];
    if (l <= 0) {
      seeds[v] = -1;
      continue;
    }
    auto it = innermost.find(l);
    if (it == innermost.end() || inward[v] > it->second.first) innermost[l] = {inward[v], v};
    if (inward[v] >= options.seedErosionMm) {
      seeds[v] = l;
      seeded.insert(l);
      ++out.seeds;
    }
  }
  for (const auto& [l, best] : innermost)
    if (!seeded.count(l)) {
      out.unseeded.push_back(l);
      for (int v = 0; v < n; ++v)
        if (atlasLabels[v] == l && inward[v] >= 0.5 * best.first) {
          seeds[v] = l;
          ++out.seeds;
        }
    }

  // 2. Watershed by depth; 3. disks.
  out.labels = seededWatershed(adjacency, depth, seeds);
  DiskCleaning first = makeGyriDisks(mesh, adjacency, vertexArea, out.labels, options.minExcludedAreaMm2);

  // 4. Borders not on a fundus take the atlas's border back.
  measureBorders(mesh, adjacency, positions, depth, options, out);
  std::set<std::pair<int, int>> kept;
  for (size_t i = 0; i < out.borders.size(); ++i)
    if (!out.verdicts[i].onFundus) kept.insert({out.borders[i].a, out.borders[i].b});
  if (!kept.empty()) {
    std::map<int, std::set<int>> partners;
    for (const auto& [a, b] : kept) partners[a].insert(b), partners[b].insert(a);
    auto revertible = [&](int v) {
      const int l = out.labels[v], t = atlasLabels[v];
      if (l <= 0 || t <= 0 || l == t) return false;
      auto it = partners.find(l);
      return it != partners.end() && it->second.count(t) > 0;
    };
    std::vector<int> touched;
    for (int v = 0; v < n; ++v)
      if (revertible(v)) {
        out.labels[v] = atlasLabels[v];
        touched.push_back(v);
      }
    // Majority filter over the reverted vertices and their neighbours: the atlas's 1 mm voxel steps smoothed.
    std::set<int> zone(touched.begin(), touched.end());
    for (int v : touched)
      for (const int* u = adjacency.neighboursBegin(v); u != adjacency.neighboursEnd(v); ++u) zone.insert(*u);
    for (int pass = 0; pass < options.atlasBorderSmoothing; ++pass) {
      std::vector<std::pair<int, int>> changes;
      for (int v : zone) {
        if (out.labels[v] <= 0) continue;
        std::map<int, int> votes;
        ++votes[out.labels[v]];
        for (const int* u = adjacency.neighboursBegin(v); u != adjacency.neighboursEnd(v); ++u)
          if (out.labels[*u] > 0) ++votes[out.labels[*u]];
        int best = out.labels[v], bestVotes = votes[best];
        for (const auto& [l, c] : votes)
          if (c > bestVotes && partners.count(out.labels[v]) && partners[out.labels[v]].count(l)) best = l, bestVotes = c;
        if (best != out.labels[v]) changes.push_back({v, best});
      }
      for (const auto& [v, l] : changes) out.labels[v] = l;
    }
    out.cleaning = makeGyriDisks(mesh, adjacency, vertexArea, out.labels, options.minExcludedAreaMm2);
    measureBorders(mesh, adjacency, positions, depth, options, out);
  } else {
    out.cleaning = first;
  }
  out.cleaning.fragmentsMerged += kept.empty() ? 0 : first.fragmentsMerged;
  out.cleaning.holesFilled += kept.empty() ? 0 : first.holesFilled;
  if (!kept.empty())
    out.cleaning.swallowed.insert(out.cleaning.swallowed.begin(), first.swallowed.begin(), first.swallowed.end());
  out.atlasBorderKept.assign(out.borders.size(), 0);
  for (size_t i = 0; i < out.borders.size(); ++i)
    if (kept.count({out.borders[i].a, out.borders[i].b})) {
      out.atlasBorderKept[i] = 1;
      out.verdicts[i].onFundus = false;
    }
  return out;
}

}  // namespace bf
