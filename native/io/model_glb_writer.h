// Binary glTF 2.0 (.glb) of the finite-element model (elements/hex_model.h),
// the "web model" the viewer loads: the boundary of each gyrus's elements, one
// node and one mesh per gyrus (named ModelGyrus::name, so a viewer can toggle
// gyri) under a root node named after the hemisphere.  Every gyrus mesh is a
// closed surface, so hiding a gyrus leaves its neighbours closed.
//
// Formats:
//  - glTF 2.0 (Khronos, https://registry.khronos.org/glTF/specs/2.0/glTF-2.0.html),
//    binary container (.glb), units mm, world RAS as in HexModel::nodes;
//  - KHR_draco_mesh_compression (required): each gyrus's triangles are one
//    Draco-compressed primitive (libdraco 1.5.5's glTF encoder, draco/io/gltf_encoder.h);
//  - EXT_mesh_features (Khronos glTF repository, extensions/2.0/Vendor/EXT_mesh_features):
//    four per-vertex feature ID sets, constant over every triangle:
//      _FEATURE_ID_0 label "element"       -> property table 0, value = element id - 1
//      _FEATURE_ID_1 label "macro_element" -> property table 1, value = macro element id - 1
//      _FEATURE_ID_2 label "gyrus"         -> property table 2, value = row of the gyrus in HexModel::gyri
//      _FEATURE_ID_3 label "lobe"          -> property table 3, value = row of the lobe in HexModel::lobes
//    (a feature ID is a row index of its table; the tables' `id` column holds the model's ids);
//  - EXT_structural_metadata (same repository): schema "brainforest_model" with the classes and
//    property tables element (id, macro_element, volume, scaled_jacobian, min_jacobian),
//    macro_element (id, name, gyrus), gyrus (id, name, lobe), lobe (id, name): ids UINT32,
//    names STRING (UTF-8, UINT32 string offsets), volume / Jacobians FLOAT64; parents are ids
//    (element.macro_element = HexElement::macroElement, not a row index).  As that extension
//    requires, buffer views are aligned to 8 bytes and both GLB chunks padded to 8 (Draco's
//    encoder aligns to 4; the writer lays the BIN chunk out again).
//
// Triangles: per gyrus, every face of its elements that is on the gyrus's
// boundary: each face whose kind is not Interior (white, pial and border
// faces), and each Interior face whose neighbour (HexElement::neighbours)
// lies in another gyrus, which is thus written twice, once in each gyrus's
// mesh, each copy with its own element's feature IDs and oriented outward
// from that element.  A face on its 4 x 4 face nodes, 9 quads -> 18
// triangles, counter-clockwise seen from outside its element
// (hexFaceCorners).  The faces of a gyrus close: every edge between two face
// nodes walked as often one way as the other (checked on the node indices;
// in a conforming model of gyri without pinched edges, every edge of the
// welded mesh is used by exactly two triangles in opposite directions), so
// the mesh encloses the gyrus's volume.  Faces share no vertices, so the
// feature IDs are constant per triangle (no normals are stored: viewers
// shade flat).
//
// Precision: positions quantized by Draco on 2^positionBits - 1 steps of each
// gyrus mesh's bounding cube; feature IDs unquantized integers (UINT8 /
// UINT16 when the table has at most 2^8 / 2^16 rows, else FLOAT32, exact up to
// 2^24 rows), so they decode exactly.  The writer decodes every primitive it
// encoded and fails if a triangle count, a feature ID or a position bound is
// not met.
#pragma once

#include <cstddef>
#include <string>

#include "core/result.h"
#include "elements/hex_model.h"

namespace bf::io {

struct ModelGlbOptions {
  int positionBits = 16;     // Draco position quantization, 8..30
  int compressionLevel = 7;  // Draco compression level 0 (fastest) .. 10 (smallest)
};

// What the writer measured (on its own decode of the file).
struct ModelGlbStats {
  std::size_t bytes = 0;            // .glb size
  std::size_t boundaryFaces = 0;    // element faces written, summed over the gyri (gyrus boundary faces)
  std::size_t interGyrusFaces = 0;  // of which copies of interior faces between two gyri (two per such face)
  std::size_t triangles = 0;        // 18 per boundary face
  double maxPositionErrorMm = 0;    // max |decoded - node| coordinate over the vertices
  double positionBoundMm = 0;       // the bound it was checked against (the largest over the gyri)
};

// The .glb bytes.  Fails (a message naming the element, gyrus or table) on an
// inconsistent model (no elements, ids or references out of range, an interior
// face whose neighbour is not an element listing it back, a gyrus whose faces
// do not close, non-finite node, negative id) or when the encoded file does
// not decode as written.
Result<std::string> encodeModelGlb(const HexModel& model, const ModelGlbOptions& options = {},
                                   ModelGlbStats* stats = nullptr);

// encodeModelGlb written atomically (io/file_io.h): nothing is left at `path`
// on failure.  Messages start with the path.
Status writeModelGlb(const std::string& path, const HexModel& model, const ModelGlbOptions& options = {},
                     ModelGlbStats* stats = nullptr);

}  // namespace bf::io
