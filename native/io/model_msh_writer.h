// The finite-element model (elements/hex_model.h) as a Gmsh mesh, for Gmsh and
// the solvers that read it (e.g. FEniCS/DOLFINx, Elmer, deal.II), with the
// elements' true tricubic geometry: 64-node third-order hexahedra (Gmsh element
// type 92, MSH_HEX_64).
//
// Format: Gmsh reference manual, "MSH file format" version 4.1, ASCII
// (https://gmsh.info/doc/texinfo/gmsh.html#MSH-file-format): $MeshFormat
// "4.1 0 8"; $PhysicalNames, one 3D physical group per gyrus (tag = gyrus id,
// name = ModelGyrus::name); $Entities, one volume per gyrus (tag = gyrus id)
// carrying that physical tag; $Nodes, one block per volume; $Elements, one
// block per volume.  Node tag = index in HexModel::nodes + 1 (the .vtu's point
// index + 1); only nodes of elements are written, each in the block of the
// lowest gyrus using it (MSH 4 classifies every node on one entity; elements of
// a neighbouring volume refer to it by tag).  Element tag = element id.
// Coordinates: shortest decimal that reads back to the same double.
//
// Node order of a type-92 element (the manual's "Node ordering": vertices, then
// the interior nodes of each edge, of each face, of the volume, the face and
// volume ones numbered recursively as the nodes of a first-order quadrangle
// or hexahedron): the 8 vertices in Gmsh (= VTK) hexahedron order; the 12 edges
// 0-1, 0-3, 0-4, 1-2, 1-5, 2-3, 2-6, 3-7, 4-5, 4-7, 5-6, 6-7, each from its first
// vertex; the 6 faces 0-3-2-1, 0-1-5-4, 0-4-7-3, 1-2-6-5, 2-3-7-6, 4-5-6-7, each
// as the 2 x 2 quadrangle of its interior nodes next to those vertices in that
// order; the 8 interior nodes next to vertices 0..7 in order.  (Gmsh's tables in
// MHexahedron.h; checked against gmsh.model.mesh.getElementProperties(92).)
#pragma once

#include <array>
#include <string>

#include "core/result.h"
#include "elements/hex_model.h"

namespace bf::io {

// Gmsh node k of a type-92 element is element node gmshHex64Order()[k] (a + 4 b + 16 c).
const std::array<int, 64>& gmshHex64Order();

// Fails (nothing at `path`) when an element refers to a node that does not
// exist or to a gyrus not in HexModel::gyri, or when the file cannot be written.
Status writeModelMsh(const std::string& path, const HexModel& model);

}  // namespace bf::io
