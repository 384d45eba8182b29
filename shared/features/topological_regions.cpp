// Classification by curvature signs and connected regions with their
// adjacency (see topological_regions.h).  Thesis Chapter III-D, Table 1.
#include "features/topological_regions.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "features/shape_metrics.h"

namespace bf {

const char* regionTypeName(RegionType type) {
  switch (type) {
    case RegionType::kProtrusion: return "protrusion";
    case RegionType::kDepression: return "depression";
    case RegionType::kSaddle: return "saddle";
    default: return "plain";
  }
}

RegionType classifyCurvatures(double k1, double k2, double flatness) {
  if (curvednessOf(k1, k2) < flatness) return RegionType::kPlain;
  const bool up = k1 >= flatness, down = k2 <= -flatness;
  if (up && down) return RegionType::kSaddle;
  if (up) return RegionType::kProtrusion;
  if (down) return RegionType::kDepression;
  return RegionType::kPlain;  // unreachable for k1 >= k2 (R <= max |k|), kept for safety
}

Result<TopologicalRegions> topologicalRegions(const TriangleMesh& mesh, const MeshAdjacency& adjacency,
                                              const std::vector<double>& k1, const std::vector<double>& k2,
                                              const RegionOptions& options) {
  const size_t nv = mesh.vertices.size();
  if (k1.size() != nv || k2.size() != nv)
    return Result<TopologicalRegions>::fail("curvatures are for " + std::to_string(k1.size()) +
                                            " vertices, the mesh has " + std::to_string(nv));
  if (!std::isfinite(options.flatness) || !std::isfinite(options.relativeFlatness) || options.relativeFlatness < 0)
    return Result<TopologicalRegions>::fail("flatness must be a finite number (relative flatness >= 0)");
  TopologicalRegions r;
  r.flatness = options.flatness;
  if (!(r.flatness > 0.0)) {
    std::vector<double> curvedness(nv);
    for (size_t v = 0; v < nv; ++v) curvedness[v] = curvednessOf(k1[v], k2[v]);
    double median = 0.0;
    if (nv) {
      std::nth_element(curvedness.begin(), curvedness.begin() + nv / 2, curvedness.end());
      median = curvedness[nv / 2];
    }
    r.flatness = options.relativeFlatness * median;
  }
  r.vertexType.resize(nv);
  for (size_t v = 0; v < nv; ++v) r.vertexType[v] = static_cast<std::uint8_t>(classifyCurvatures(k1[v], k2[v], r.flatness));

  std::vector<double> vertexArea(nv, 0.0);
  for (const auto& t : mesh.triangles) {
    const double third =
        (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).norm() / 6.0;
    for (int c = 0; c < 3; ++c) vertexArea[t[c]] += third;
  }
  // Flood fill over mesh edges within one type.
  r.vertexRegion.assign(nv, -1);
  std::vector<int> stack;
  for (size_t seed = 0; seed < nv; ++seed) {
    if (r.vertexRegion[seed] >= 0) continue;
    const int id = static_cast<int>(r.regionType.size());
    const std::uint8_t type = r.vertexType[seed];
    r.regionType.push_back(type);
    r.regionVertexCount.push_back(0);
    r.regionArea.push_back(0.0);
    r.vertexRegion[seed] = id;
    stack.assign(1, static_cast<int>(seed));
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      ++r.regionVertexCount[id];
      r.regionArea[id] += vertexArea[v];
      for (const int* w = adjacency.neighboursBegin(v); w != adjacency.neighboursEnd(v); ++w)
        if (r.vertexRegion[*w] < 0 && r.vertexType[*w] == type) {
          r.vertexRegion[*w] = id;
          stack.push_back(*w);
        }
    }
  }
  for (size_t v = 0; v < nv; ++v)
    for (const int* w = adjacency.neighboursBegin(static_cast<int>(v)); w != adjacency.neighboursEnd(static_cast<int>(v)); ++w) {
      const int a = r.vertexRegion[v], b = r.vertexRegion[*w];
      if (a < b) r.adjacency.push_back({a, b});
    }
  std::sort(r.adjacency.begin(), r.adjacency.end());
  r.adjacency.erase(std::unique(r.adjacency.begin(), r.adjacency.end()), r.adjacency.end());
  return r;
}

}  // namespace bf
