// The passes of the reconstruction from contours after the slabs, each in its
// own file, in the order Reconstructor::run (reconstruct_from_contours.cpp)
// applies them.  Each reads the slab set and replaces whole slabs by rebuilt
// prisms (SlabSet::install), so that later passes see its result.
#pragma once

#include <utility>
#include <vector>

#include "contours/contour_stack.h"
#include "core/result.h"
#include "reconstruct/reconstruct_from_contours.h"
#include "reconstruct/slab_set.h"

namespace bf {

// Tunnel cuts (tunnel_cuts.cpp): returns the overlap components dropped.
int cutTunnels(SlabSet& set, const Progress& progress);

// Loops of the complement and islands (complement_loops.cpp).
struct ComplementLoopCounts {
  int replaced = 0;  // Delaunay slabs replaced by prisms to close a loop of the complement
  int islands = 0;   // Delaunay slabs replaced by prisms that join an island through the overlap
};
// The complement's graph as closeComplementLoops leaves it, for the caps:
// per section, per contour, the complement region outside it (a node; the
// end sections' open onto the half-spaces beyond, `below` and `above`), per
// section the node of its unbounded region, and per slab its joins.
struct ComplementGraph {
  bool known = false;
  int nodes = 0, below = 0, above = 0;
  std::vector<std::vector<int>> outsideOf;
  std::vector<int> exterior;
  std::vector<std::vector<std::pair<int, int>>> joins;
};
ComplementLoopCounts closeComplementLoops(SlabSet& set, const Progress& progress, ComplementGraph* graph = nullptr);

// Complement caps (complement_caps.cpp): the loops of the complement through
// prism slabs, each closed by lids over a section's hole; returns the holes capped.
int capComplementLoops(SlabSet& set, const ComplementGraph& graph, const Progress& progress);

// Sulcal channels and bridges (sulcal_channels.cpp); channelReach in section
// spacings (ReconstructionOptions::channelReach).
struct SulcalChannelCounts {
  int channels = 0;
  int bridges = 0;
};
SulcalChannelCounts cutSulcalChannels(SlabSet& set, double channelReach, const Progress& progress);

// Assembly (assembly.cpp): the faces of the kept tetrahedra not shared by two
// slabs become the surface, in world mm, and the tetrahedra the solid; fills
// result's surface, solid, vertexSection, contourVertices and
// contourInputPoint.  Frees the slabs as it copies them.
void assembleSurface(SlabSet& set, const ContourStack& stack, ContourReconstruction& result);

}  // namespace bf
