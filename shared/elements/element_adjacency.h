// Face neighbours of the elements of a HexModel and what lies across each
// face with none (white, pial or the neocortex border): elements that share a
// face share its nodes (elements/hex_model.h), so two faces are one when their
// four corner nodes are the same.  Also the check of thesis V-B property (iii),
// "topologically compatible": every face shared by at most two elements, and
// a face with no neighbour only where the model has a boundary.
#pragma once

#include <array>
#include <vector>

#include "core/result.h"
#include "elements/hex_model.h"

namespace bf {

// The local node indices (a + 4 b + 16 c) of face f's four corners, in the
// order that walks the face counter-clockwise seen from outside the element.
std::array<int, 4> hexFaceCorners(HexFace face);

struct AdjacencyReport {
  long long interiorFaces = 0;  // faces shared by two elements
  long long whiteFaces = 0, pialFaces = 0, borderFaces = 0;
};

// Fills every element's neighbours and faces.  Fails when a face is shared by
// more than two elements, or when an element's w = 0 (w = 1) face has a
// neighbour although the element is in the first (last) layer, or when a side
// face inside its ME (not on the ME's side) has none: the subdivision did not
// conform, a bug to report, not an input to repair.
Result<AdjacencyReport> connectElements(HexModel& model);

// The "drawer" of issue 17: element `element` and every element within `rings` steps across shared faces
// (HexElement::neighbours, filled by connectElements or read from model.json), breadth first: ids in
// increasing order, the element itself included (rings 0: just it).  Empty when `element` is not an id of
// the model.
std::vector<int> elementRings(const HexModel& model, int element, int rings);

}  // namespace bf
