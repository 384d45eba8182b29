// The finite-element model of the neocortex (thesis V-B, VI-D/E; issue 16):
// hexahedral elements between the white and the pial surface in the
// hierarchy hemisphere -> lobe -> gyrus -> macro element -> element, the
// "chest of drawers".  Plain data, filled by elements/hex_subdivision and
// read by the exports (native/io: model.json, model.vtu, model.msh,
// model.glb) and by point location (elements/point_location).
//
// Geometry of an element: the tricubic Lagrange interpolant of 64 nodes at the
// local parameters (a, b, c) / 3, a, b, c = 0..3, sampled from its hexahedral
// macro element's map.  Node (a, b, c) is element.nodes[a + 4 b + 16 c]: a runs
// along the ME's u, b along v, c along w (white -> pial).  Two elements that
// share a face share its 16 nodes (indices into HexModel::nodes), so the map is
// continuous across the face: the interpolant on a face depends only on them.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace bf {

// Faces of an element: w = 0 (on the white), w = 1 (pial), then the ME's sides
// in its order: v = 0, u = 1, v = 1, u = 0 (side 0..3 of docs/formats.md
// "Macro elements").
enum class HexFace : int { White = 0, Pial = 1, V0 = 2, U1 = 3, V1 = 4, U0 = 5 };

// What lies across a face.
enum class FaceKind : unsigned char {
  Interior = 0,  // another element (HexElement::neighbours)
  White = 1,     // the white surface
  Pial = 2,      // the pial surface
  Border = 3,    // the neocortex border (the ME side has no neighbour)
};

struct HexElement {
  int id = 0;            // 1..N, the position in HexModel::elements + 1
  int macroElement = 0;  // ME id (HexModel::macroElements[id - 1])
  int gyrus = 0, lobe = 0;
  std::array<int, 3> index{};           // (i, j, k) of the element in its ME's (u, v, w) grid
  std::array<double, 2> u{}, v{}, w{};  // its parameter range in the ME (w: the layer's fraction of depth)
  std::array<int, 64> nodes{};          // into HexModel::nodes, a + 4 b + 16 c
  std::array<int, 6> neighbours{};      // element id across each HexFace, 0 where none
  std::array<FaceKind, 6> faces{};
  double volume = 0;          // mm^3 (Gauss quadrature of the tricubic map)
  double scaledJacobian = 0;  // Verdict's hexahedral scaled Jacobian of the 8 corners
  double minJacobian = 0;     // smallest det(dx/d(a,b,c)) sampled over the element, mm^3
};

struct ModelLobe {
  int id = 0;
  std::string name;
};

struct ModelGyrus {
  int id = 0, lobe = 0;
  std::string name;
};

struct ModelMacroElement {
  int id = 0, gyrus = 0, lobe = 0;
  std::string name;
  std::array<int, 4> neighbours{};  // ME id across side 0..3 (docs/formats.md "Macro elements"), 0 on the border
  std::array<int, 3> elements{};    // counts in u, v, w
  int firstElement = 0;           // id of its first element (ids are consecutive within an ME)
};

struct HexModel {
  std::string hemisphere;  // "left" or "right"
  std::vector<ModelLobe> lobes;
  std::vector<ModelGyrus> gyri;  // the gyri that have MEs, in id order
  std::vector<ModelMacroElement> macroElements;  // in id order, macroElements[k - 1].id == k
  std::vector<Eigen::Vector3d> nodes;            // world mm, RAS
  std::vector<HexElement> elements;              // in id order

  // VTK corner order of an element's 8 corners (a, b, c in {0, 3}): bottom (white) face
  // (0,0,0) (3,0,0) (3,3,0) (0,3,0), then the top (pial) face the same way; positive
  // orientation since u x v and w both point out of the brain.
  static constexpr std::array<int, 8> kCornerNodes = {0, 3, 15, 12, 48, 51, 63, 60};
};

}  // namespace bf
