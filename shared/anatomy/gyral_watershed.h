// Seeded watershed on a surface mesh (Meyer 1991, "Un algorithme optimal de
// ligne de partage des eaux"; Rettmann et al. 2002 for sulcal basins): from
// seeds on the gyral crowns, vertices are flooded in increasing order of
// sulcal depth, each taking the label of the neighbour the flood reached it
// from.  Fronts from two neighbouring crowns climb down their walls and meet
// on the deepest line between them: the fundus.  Where no fold separates them
// the meeting line is arbitrary, which sulcal_fundus.h detects.
#pragma once

#include <vector>

#include "surfaces/mesh_adjacency.h"

namespace bf {

// seeds[v] > 0: a seed of that label (kept); 0: to be flooded; < 0: outside the domain (never flooded, never
// floods).  height: the flooding order (sulcal depth, mm).  Returns the labels: seeds and flooded vertices
// labelled; vertices outside the domain or unreachable from any seed 0.
// A vertex reached by two fronts goes to the one that reached it first (the offer from the lower vertex); an exact
// tie (both from the same height) by a hash of vertex and label, unbiased and independent of threads or platform.
std::vector<int> seededWatershed(const MeshAdjacency& adjacency, const std::vector<double>& height,
                                 const std::vector<int>& seeds);

}  // namespace bf
