// The graph the topology passes reason on (tunnel_cuts.cpp,
// complement_loops.cpp, sulcal_channels.cpp): its nodes are the regions of
// every section (pieces of the solid in its plane, and dually the holes and
// the unbounded region), its links the slabs' connections between them.  A
// genus-0 object without cavity leaves both graphs acyclic (a cycle is a
// tunnel, or a loop of the complement), so a slab whose links close a cycle
// is where the sections lie about the topology, typically a thin oblique
// sulcus seen as overlap.  A slab's links are read from its lateral surface
// (the faces off the section planes): which contours each piece bounds, and
// each piece's Euler characteristic, which together say whether two
// constructions of the slab (Delaunay, prisms) have the same topology.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/union_find.h"

#include "reconstruct/slab_set.h"

namespace bf {

// A slab's lateral surface: its faces not in a section plane, their vertices
// numbered densely by sorting (not hashing: the numbering and everything
// counted on it are the same whatever the ids' values) and joined into
// connected pieces.
struct LateralPieces {
  LateralPieces(const std::vector<std::array<int, 3>>& slabFaces,
                const std::function<bool(const std::array<int, 3>&)>& inPlane);
  int local(int g) const;                 // the dense id of global id g, -1 when no lateral face has it
  std::vector<int> ids;                   // dense id -> global id, ascending
  std::vector<std::array<int, 3>> faces;  // the lateral faces, dense ids
  std::vector<std::uint64_t> edges;       // their edges (edgeKey of dense ids), each once, ascending
  UnionFind sets;                         // the pieces, over dense ids
};

// Slab k's lateral surface as pieces: per contour of sections k and k + 1 (in
// order) the piece it bounds, numbered by first appearance (a contour with no
// lateral face is a piece of its own), then each piece's Euler
// characteristic.  Ids from firstNew on in `faces` are the slab's own new
// points.  {-1} for a closed piece bounding no contour, which matches no
// other signature.  Numbered by sorting, not hashing, so equal topology gives
// equal vectors.
std::vector<int> lateralSignature(const SlabSet& set, const std::vector<std::array<int, 3>>& faces, int k,
                                  int firstNew);

}  // namespace bf
