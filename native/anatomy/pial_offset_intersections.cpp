// removeOffsetIntersections (anatomy/pial_offset_intersections.h).
#include "anatomy/pial_offset_intersections.h"

#include <chrono>
#include <string>

#include "reconstruct/self_intersection.h"

namespace bf {

Result<OffsetIntersections> removeOffsetIntersections(const TriangleMesh& white, const MeshAdjacency& adjacency,
                                                      PialOffset& offset, const PialOffsetOptions& options,
                                                      int maxRounds) {
  using R = Result<OffsetIntersections>;
  const auto start = std::chrono::steady_clock::now();
  const int nv = static_cast<int>(white.vertices.size());
  const size_t nt = white.triangles.size();
  // The union: white triangles 0..T-1, pial triangles T..2T-1 on vertices offset by #V.
  TriangleMesh both;
  both.vertices = white.vertices;
  both.triangles = white.triangles;
  for (const auto& t : white.triangles) both.triangles.push_back({t[0] + nv, t[1] + nv, t[2] + nv});
  auto place = [&] {
    both.vertices.resize(nv);
    const std::vector<Eigen::Vector3d> pial = offset.pialVertices(white.vertices);
    both.vertices.insert(both.vertices.end(), pial.begin(), pial.end());
  };
  place();
  std::vector<uint8_t> flagged(2 * nt, 0);
  for (size_t f = nt; f < 2 * nt; ++f) flagged[f] = 1;
  OffsetIntersections out;
  std::vector<uint8_t> everShrunk(nv, 0);
  for (int round = 0;; ++round) {
    auto hits = selfIntersectingTriangles(both, flagged);
    if (!hits) return R::fail("pial offset intersections: " + hits.message());
    std::vector<int> vertices;
    std::vector<uint8_t> seen(nv, 0);
    int pialHits = 0;
    for (int f : *hits) {
      if (f < static_cast<int>(nt)) continue;  // a white triangle: its pial partner is in the list too
      ++pialHits;
      for (int v : white.triangles[f - nt])
        if (!seen[v]) seen[v] = 1, vertices.push_back(v);
    }
    if (round == 0) out.firstTriangles = pialHits;
    if (vertices.empty()) break;
    if (round == maxRounds)
      return R::fail("the offset pial surface still meets itself or the white surface at " + std::to_string(pialHits) +
                     " triangles after " + std::to_string(maxRounds) + " rounds (guarantee self_intersection_free)");
    const std::vector<int> changed = shrinkOffset(white, offset, vertices, options);
    if (changed.empty())
      return R::fail("the offset pial surface meets itself or the white surface at " + std::to_string(pialHits) +
                     " triangles where the columns are already " + std::to_string(options.leastThicknessMm) +
                     " mm (guarantee self_intersection_free)");
    for (int v : changed) everShrunk[v] = 1;
    ++out.rounds;
    place();
    // Only the pial triangles of moved vertices can meet anything new; those that met something and did not move
    // are tested again too, so that none is forgotten.
    std::fill(flagged.begin(), flagged.end(), 0);
    for (int f : *hits)
      if (f >= static_cast<int>(nt)) flagged[f] = 1;
    for (int v : changed)
      for (int k = adjacency.triangleOffsets[v]; k < adjacency.triangleOffsets[v + 1]; ++k)
        flagged[nt + adjacency.vertexTriangles[k]] = 1;
  }
  for (uint8_t s : everShrunk) out.verticesShrunk += s;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace bf
