// Taubin λ|μ smoothing; see taubin_smoothing.h.
#include "surfaces/taubin_smoothing.h"

#include "core/parallel.h"

namespace bf {
namespace {

// One umbrella step x' = x + f (mean of neighbours - x), split over the cores by vertex range.
void umbrellaStep(const MeshAdjacency& adjacency, double factor, const std::vector<Eigen::Vector3d>& from,
                  std::vector<Eigen::Vector3d>& to) {
  const int n = static_cast<int>(from.size());
  auto range = [&](int begin, int end) {
    for (int v = begin; v < end; ++v) {
      const int valence = adjacency.valence(v);
      if (valence == 0) {
        to[v] = from[v];
        continue;
      }
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const int* u = adjacency.neighboursBegin(v); u != adjacency.neighboursEnd(v); ++u) mean += from[*u];
      mean /= valence;
      to[v] = from[v] + factor * (mean - from[v]);
    }
  };
  const int half = n / 2;
  parallelInvoke({[&] { range(0, half); }, [&] { range(half, n); }});
}

}  // namespace

std::vector<Eigen::Vector3d> taubinSmoothing(const TriangleMesh& mesh, const MeshAdjacency& adjacency,
                                             const TaubinOptions& options) {
  std::vector<Eigen::Vector3d> a = mesh.vertices, b(mesh.vertices.size());
  for (int i = 0; i < options.iterations; ++i) {
    umbrellaStep(adjacency, options.lambda, a, b);
    umbrellaStep(adjacency, options.mu, b, a);
  }
  return a;
}

}  // namespace bf
