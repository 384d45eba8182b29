// Nesting of the disjoint contours of one section and the orientation
// convention of the contour stage (thesis Chapter II-B: "simple polygons with
// uniform orientations").  Depth follows the even-odd rule: a contour's depth
// is the number of contours that enclose it, so even depths bound material
// and odd depths bound holes.
#pragma once

#include <vector>

#include "contours/contour_stack.h"

namespace bf {

// Depth (number of enclosing contours) and parent (the innermost enclosing
// contour, or -1) of each contour.  Contours must be simple and pairwise
// disjoint (not touching); then one vertex decides containment.
void computeNesting(const std::vector<Contour>& contours, std::vector<int>& depth, std::vector<int>& parent);

// Fill section.depth and section.parent and orient contours: even depth
// counter-clockwise, odd depth clockwise (reversing point order, first point kept).
void normalizeSection(Section& section);

}  // namespace bf
