// Extremal points (thesis Chapter III-D): crest points on protrusions and
// valley points on depressions, where the dominant principal curvature is
// extremal across the fold.  The thesis defines them as zeros of e_max in its
// signs (concave positive), where on a depression kappa_max is the fold's
// curvature; with convex-positive signs (principal_curvatures.h) the fold's
// curvature is k1 on a protrusion and k2 on a depression, so:
//   crest point:  protrusion, k1 >= |k2|,  e_max = dk1/dt1 = 0, d2k1/dt1^2 < 0 (k1 maximal across)
//   valley point: depression, -k2 >= |k1|, e_min = dk2/dt2 = 0, d2k2/dt2^2 > 0 (k2 minimal across)
//
// Local search: the thesis restricts the search to one topological region at
// a time (region boundaries are the flattest places, where no extremal point
// lies) and looks for vertices where e approximates zero.  Here each vertex of
// a protrusion (depression) predicts from its fitted e and de/dt where the
// zero of e lies on the line p + delta t, delta = -e / (de/dt), and is an
// extremal point when that zero falls within half its mean edge length h:
// |delta| <= h / 2.  So the vertices nearest to a ridge line report it, about
// one per edge length along the line, and `position` is the sub-vertex
// estimate p + delta t.  Cost O(#V), since the fits are local.
#pragma once

#include <cstdint>
#include <vector>

#include "features/extremality.h"
#include "features/principal_curvatures.h"
#include "features/topological_regions.h"
#include "surfaces/mesh_adjacency.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

// Principal directions are undefined at umbilics, so a fold line needs
// k1 - k2 >= kMinFoldAnisotropy max(|k1|, |k2|) (shape index below ~0.87 on
// protrusions, above ~-0.87 on depressions); caps and cups report no point.
constexpr double kMinFoldAnisotropy = 0.2;

enum class ExtremalKind : std::uint8_t { kCrest = 1, kValley = 2 };

struct ExtremalPoints {
  std::vector<int> vertex;            // #P, the vertex that found the point
  std::vector<std::uint8_t> kind;     // #P, ExtremalKind
  std::vector<int> region;            // #P, region index (TopologicalRegions)
  std::vector<double> position;       // 3 #P, p + delta t (mm)
  std::vector<double> curvature;      // #P, the fold's curvature there (k1 on crests, k2 on valleys), 1/mm
};

ExtremalPoints extremalPoints(const TriangleMesh& mesh, const MeshAdjacency& adjacency, const PrincipalCurvatures& curvatures,
                              const Extremality& extremality, const TopologicalRegions& regions);

}  // namespace bf
