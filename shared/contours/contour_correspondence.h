// Correspondence between the contours of adjacent sections (thesis Chapter
// II-B, the "correspondence problem"): contour i of section k and contour j
// of section k+1 belong to the same object when the regions they bound
// overlap in projection along the section normal.
//
// The region a contour bounds is its face: the part of its interior not
// inside any of its children (for an outer boundary, the material; for a
// hole, the void minus islands).  Only faces of the same kind (depth parity)
// are linked, so an outer boundary links to outer boundaries and a hole to
// holes.  Overlap is decided on a common raster of the (u, v) plane by
// scanline even-odd filling (each row's crossings, sorted, alternate between
// a contour's face and its parent's face), which costs O(pixels + crossings)
// per section instead of pairwise polygon clipping.
#pragma once

#include <vector>

#include "contours/contour_stack.h"

namespace bf {

// Links for every pair of adjacent sections, ordered by (section, from, to).
// Sections must be normalized (depth and parent filled, contours disjoint).
// `rasterStep` (mm) is the pixel size; faces overlapping by less than about
// one pixel may go unlinked.  The raster is coarsened if it would exceed ~4
// million pixels.
std::vector<ContourLink> linkAdjacentSections(const std::vector<Section>& sections, double rasterStep);

}  // namespace bf
