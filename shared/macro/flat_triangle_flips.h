// Exactly flat triangles (three collinear vertices: the float32 rounding of
// a surface file leaves a few) flipped away before the layout is cut: the
// longest edge of such a triangle is swapped for the diagonal to the apex
// of its neighbour (Lawson's flip).  The flat triangle's apex lies on that
// edge, so the two new triangles cover exactly the old pair: the surface is
// the same point set, the vertices unchanged.  The square maps need it:
// mean value weights are undefined on a flat triangle (Floater 2003).
#pragma once

#include "surfaces/triangle_mesh.h"

namespace bf {

// Returns the number of flips made; a flat triangle whose flip would make another flat one, or a duplicate
// edge, is left (the count of those is `left`).
int flipFlatTriangles(TriangleMesh& mesh, int* left = nullptr);

}  // namespace bf
