// The conforming quadrilateral layout of the neocortex (thesis V-C: each
// gyrus mapped onto templates over the unit square; the issue's "no
// T-junctions").  The faces of gyral_faces (gyri cut along their lines of
// symmetry and ribs) and the neocortex border form a graph on the white
// surface whose nodes are the points where three or more faces (or two and
// the non-neocortex) meet.  A face with 4 nodes is a quadrilateral, and so
// is one with 2 (a digon) once the middles of its two sides are nodes; any
// other face is split into n quadrilaterals about its centre, as a
// Catmull-Clark step does (Catmull and Clark 1978): a node at the middle of
// each of its sides and straight cuts from the centre to them in the face's
// map onto a regular polygon.  A side split on one face is split on the
// face across it at the same vertex; a quadrilateral face with one side
// split carries the split to the opposite side (the chords of quad layouts,
// as motorcycle-graph layouts trace them, Eppstein et al. 2008), so every
// side is shared whole by the two macro elements it separates.  A digon
// whose border with the non-neocortex passes a reflex point (a polar gyrus
// cut open by the medial wall: ~300 degrees at its pole) would give an
// element with a reflex corner; that point becomes a corner of a triangle,
// cut from it to the middle of the opposite side, each half split about its
// centre: the opposite side is split at its quarters too, and quadrilaterals
// carry a split of k points to their opposite side as k parallel chords.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/result.h"
#include "macro/gyral_faces.h"
#include "macro/layout_mesh.h"

namespace bf {

enum class LayoutNodeKind : signed char { None = 0, Centre = 1, Midpoint = 2, Extra = 3, Junction = 4 };

struct LayoutElement {
  int gyrus = 0, face = 0;
  std::array<int, 4> corners{};             // layout mesh vertices, in the border's orientation, corner 0 first
  std::array<std::vector<int>, 4> sides;    // side i: vertices from corner i to corner i + 1
  std::array<int, 4> neighbour{-1, -1, -1, -1}, neighbourSide{-1, -1, -1, -1};  // index into elements, -1 border
  std::vector<int> triangles;
};

struct QuadLayout {
  std::vector<LayoutElement> elements;   // ordered by gyrus, face, then around the face
  std::vector<int> elementOfTriangle;    // per layout-mesh triangle, -1 non-neocortex
  std::vector<LayoutNodeKind> nodeKind;  // per layout-mesh vertex
  int faces = 0, splitFaces = 0, cuts = 0;
  int tJunctions = 0;
};

// Cuts the layout into `mesh` (whose triangle labels become the face ids) and returns it.
Result<QuadLayout> buildQuadLayout(LayoutMesh& mesh, const GyralFaces& faces);

}  // namespace bf
