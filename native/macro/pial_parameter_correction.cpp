// Pial parameter correction (see pial_parameter_correction.h).
#include "macro/pial_parameter_correction.h"

#include <array>
#include <atomic>
#include <string>
#include <unordered_map>

#include "core/parallel.h"
#include "macro/uv_locator.h"
#include "splines/point_inversion.h"

namespace bf {

Result<PialCorrectionStats> correctPialParameters(
    const TriangleMesh& pial, const std::vector<int>& element, std::vector<Eigen::Vector2d>& uv,
    bool layOutFirst, std::vector<BSplineSurface>& patches, std::vector<PialGrid>& grids, int rounds,
    const std::function<Result<BSplineSurface>(int, const PialGrid&)>& refit) {
  using R = Result<PialCorrectionStats>;
  const int M = static_cast<int>(patches.size());
  const int n = static_cast<int>(pial.vertices.size());
  if (static_cast<int>(element.size()) != n || static_cast<int>(uv.size()) != n ||
      static_cast<int>(grids.size()) != M)
    return R::fail("pial parameter correction: sizes do not match");
  std::vector<std::vector<int>> vertices(M), triangles(M);
  for (int p = 0; p < n; ++p)
    if (element[p] >= 0 && element[p] < M) vertices[element[p]].push_back(p);
  for (int t = 0; t < static_cast<int>(pial.triangles.size()); ++t) {
    const auto& f = pial.triangles[t];
    const int k = element[f[0]];
    if (k >= 0 && element[f[1]] == k && element[f[2]] == k) triangles[k].push_back(t);
  }
  PialCorrectionStats stats;
  std::vector<std::string> errors(M);
  for (int round = 0; round < rounds; ++round) {
    std::atomic<long> resampled{0}, nodes{0}, laidOut{0};
    parallelForDynamic(M, [&](size_t k) {
      // Parameters of the element's vertices on its current patch; a closest point on the border means
      // the vertex lies beyond the patch, and its triangles are left out.
      std::vector<Eigen::Vector2d> localUv(vertices[k].size());
      std::vector<char> inside(vertices[k].size(), 0);
      std::unordered_map<int, int> local;
      local.reserve(vertices[k].size());
      const double eps = 1e-9;
      for (size_t i = 0; i < vertices[k].size(); ++i) {
        const int p = vertices[k][i];
        local.emplace(p, static_cast<int>(i));
        if (round == 0 && layOutFirst) {
          localUv[i] = uv[p];
          inside[i] = uv[p].x() > eps && uv[p].x() < 1 - eps && uv[p].y() > eps && uv[p].y() < 1 - eps;
          laidOut += inside[i];
          continue;
        }
        PointInversionOptions o;
        o.maxIterations = 20;
        o.parameterTolerance = 1e-10;
        o.hasStart = true;
        o.startU = uv[p].x();
        o.startV = uv[p].y();
        auto inv = invertPoint(patches[k], pial.vertices[p], o);
        if (!inv) continue;
        uv[p] = localUv[i] = Eigen::Vector2d(inv->u, inv->v);
        inside[i] = inv->u > eps && inv->u < 1 - eps && inv->v > eps && inv->v < 1 - eps;
        laidOut += inside[i];
      }
      std::vector<std::array<int, 3>> tris;
      for (int t : triangles[k]) {
        std::array<int, 3> f;
        bool ok = true;
        for (int c = 0; c < 3; ++c) {
          f[c] = local.at(pial.triangles[t][c]);
          ok = ok && inside[f[c]];
        }
        if (ok) tris.push_back(f);
      }
      PialGrid& g = grids[k];
      nodes += static_cast<long>(g.u.size() * g.v.size());
      if (tris.empty()) return;
      const UvLocator locator(localUv, tris);
      long count = 0;
      for (size_t i = 0; i < g.u.size(); ++i)
        for (size_t j = 0; j < g.v.size(); ++j) {
          double minWeight = 0;
          const auto [t, w] = locator.locate(Eigen::Vector2d(g.u[i], g.v[j]), &minWeight);
          // Folded layouts (triangles turned over in (u, v)) are not located; nor is a node outside.
          if (t < 0 || minWeight < -1e-9) continue;
          Eigen::Vector3d x = Eigen::Vector3d::Zero();
          for (int c = 0; c < 3; ++c) x += w[c] * pial.vertices[vertices[k][tris[t][c]]];
          double* value = &g.values[(i * g.v.size() + j) * 3];
          for (int d = 0; d < 3; ++d) value[d] = x[d];
          ++count;
        }
      resampled += count;
      auto fit = refit(static_cast<int>(k), g);
      if (!fit) {
        errors[k] = fit.message();
        return;
      }
      patches[k] = std::move(*fit);
    });
    for (int k = 0; k < M; ++k)
      if (!errors[k].empty())
        return R::fail("pial parameter correction, macro element " + std::to_string(k + 1) + ": " +
                       errors[k]);
    stats.rounds = round + 1;
    stats.resampledNodes = resampled;
    stats.nodes = nodes;
    stats.insideVertices = laidOut;
  }
  return stats;
}

}  // namespace bf
