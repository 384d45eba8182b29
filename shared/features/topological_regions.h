// Topological regions (thesis Chapter III-D, Table 1 and Figure 11): every
// vertex is classified by the signs of its principal curvatures, and
// connected vertices of one type form a region; regions sharing a mesh edge
// are adjacent (the Curvature Region Representation of the thesis's ref. [57]).
//
// Table 1 in this module's signs (convex positive, principal_curvatures.h;
// the thesis's kappa is -k, so its [-, -] protrusion is our [+, +]):
//   plain       curvedness R < flatness                    (thesis [0, 0])
//   protrusion  k1 >= flatness and k2 > -flatness          ([-, -] or [0, -])
//   depression  k2 <= -flatness and k1 < flatness          ([+, +] or [+, 0])
//   saddle      k1 >= flatness and k2 <= -flatness         ([+, -])
// A curvature counts as 0 when |k| < flatness.  Since R <= max(|k1|, |k2|),
// R >= flatness implies one curvature is non-zero, so the four cases cover
// every vertex.  Flatness is in 1/mm; by default (flatness <= 0) it is
// relativeFlatness x the median curvedness of the mesh, which makes the
// classification independent of the mesh's scale.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/result.h"
#include "surfaces/mesh_adjacency.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

enum class RegionType : std::uint8_t { kPlain = 0, kProtrusion = 1, kDepression = 2, kSaddle = 3 };

const char* regionTypeName(RegionType type);  // "plain", "protrusion", "depression", "saddle"

RegionType classifyCurvatures(double k1, double k2, double flatness);

struct RegionOptions {
  double flatness = 0.0;           // 1/mm; <= 0: relativeFlatness x median curvedness
  double relativeFlatness = 0.25;  // used when flatness <= 0
};

struct TopologicalRegions {
  double flatness = 0.0;                    // the threshold used (1/mm)
  std::vector<std::uint8_t> vertexType;     // #V, RegionType
  std::vector<int> vertexRegion;            // #V, index into the region arrays
  std::vector<std::uint8_t> regionType;     // #R, RegionType
  std::vector<int> regionVertexCount;       // #R
  std::vector<double> regionArea;           // #R, mm^2 (one third of each incident triangle per vertex)
  std::vector<std::array<int, 2>> adjacency;  // region pairs (a < b) joined by at least one mesh edge, sorted
};

// k1, k2: #V each (k1 >= k2).  Fails on a size mismatch or a non-finite flatness.
Result<TopologicalRegions> topologicalRegions(const TriangleMesh& mesh, const MeshAdjacency& adjacency,
                                              const std::vector<double>& k1, const std::vector<double>& k2,
                                              const RegionOptions& options = {});

}  // namespace bf
