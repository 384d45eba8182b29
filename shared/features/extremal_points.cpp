// Crest and valley points as zeros of the extremality inside protrusions and
// depressions (see extremal_points.h).  Thesis Chapter III-D.
#include "features/extremal_points.h"

#include <algorithm>
#include <cmath>

namespace bf {

ExtremalPoints extremalPoints(const TriangleMesh& mesh, const MeshAdjacency& adjacency, const PrincipalCurvatures& pc,
                              const Extremality& ex, const TopologicalRegions& regions) {
  ExtremalPoints out;
  const int nv = static_cast<int>(mesh.vertices.size());
  if (pc.k1.size() != static_cast<size_t>(nv) || ex.eMax.size() != static_cast<size_t>(nv) ||
      regions.vertexType.size() != static_cast<size_t>(nv))
    return out;
  for (int v = 0; v < nv; ++v) {
    const auto type = static_cast<RegionType>(regions.vertexType[v]);
    double e, rate;
    const double* dir;
    ExtremalKind kind;
    // t is undefined at umbilics (caps, cups, a sphere): only anisotropic points can be on a fold line.
    const bool anisotropic = pc.k1[v] - pc.k2[v] >= kMinFoldAnisotropy * std::max(std::abs(pc.k1[v]), std::abs(pc.k2[v]));
    if (!anisotropic) continue;
    if (type == RegionType::kProtrusion && pc.k1[v] >= std::abs(pc.k2[v])) {
      e = ex.eMax[v], rate = ex.eMaxRate[v], dir = &pc.direction1[3 * v], kind = ExtremalKind::kCrest;
      if (!(rate < 0.0)) continue;
    } else if (type == RegionType::kDepression && -pc.k2[v] >= std::abs(pc.k1[v])) {
      e = ex.eMin[v], rate = ex.eMinRate[v], dir = &pc.direction2[3 * v], kind = ExtremalKind::kValley;
      if (!(rate > 0.0)) continue;
    } else {
      continue;
    }
    const int valence = adjacency.valence(v);
    if (valence == 0) continue;
    double h = 0.0;
    for (const int* w = adjacency.neighboursBegin(v); w != adjacency.neighboursEnd(v); ++w)
      h += (mesh.vertices[*w] - mesh.vertices[v]).norm();
    h /= valence;
    const double delta = -e / rate;
    if (!(std::abs(delta) <= 0.5 * h)) continue;
    out.vertex.push_back(v);
    out.kind.push_back(static_cast<std::uint8_t>(kind));
    out.region.push_back(regions.vertexRegion[v]);
    for (int k = 0; k < 3; ++k) out.position.push_back(mesh.vertices[v][k] + delta * dir[k]);
    out.curvature.push_back(kind == ExtremalKind::kCrest ? pc.k1[v] : pc.k2[v]);
  }
  return out;
}

}  // namespace bf
