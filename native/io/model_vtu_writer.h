// The finite-element model (elements/hex_model.h) as a VTK XML UnstructuredGrid
// (.vtu) for ParaView and VTK, with the elements' true tricubic geometry: one
// cell per element of type VTK_LAGRANGE_HEXAHEDRON (72), order 3, 64 points.
//
// Format: VTK File Formats, "XML File Formats" / UnstructuredGrid
// (https://docs.vtk.org/en/latest/design_documents/VTKFileFormats.html), file
// version 2.1, the first whose Lagrange hexahedra use VTK 9's point order
// (readers renumber files < 2.1 from VTK 8's, vtkUpdateCellsV8toV9).  Point
// order inside a cell: VTK 9's vtkHigherOrderHexahedron::PointIndexFromIJK:
// the 8 corners in VTK hexahedron order (HexModel::kCornerNodes), then the 12
// edges (i-edges at k = 0: j = 0, then the j-edge at i = 1, the i-edge at j = 1,
// the j-edge at i = 0; the same at k = 1; then the k-edges at (i, j) = (0, 0),
// (1, 0), (1, 1), (0, 1)), each along increasing parameter; then the faces i = 0,
// i = 1 (j fastest, then k), j = 0, j = 1 (i fastest, then k), k = 0, k = 1 (i
// fastest, then j); then the interior (i fastest, then j, then k).  (i, j, k) are
// the element's (a, b, c), so VTK's parametric (r, s, t) are the element's local
// parameters.
//
// Encoding: appended raw binary (header_type UInt64, little endian), which is
// about a third of the size of base64 text and needs no zlib: points Float64
// (all of HexModel::nodes, point p is node p), connectivity and offsets Int32
// (node indices are int in the model), types UInt8.  Cell data: Int32 lobe,
// gyrus, macro_element, element (ids), Float64 scaled_jacobian and volume (mm^3).
#pragma once

#include <array>
#include <string>

#include "core/result.h"
#include "elements/hex_model.h"

namespace bf::io {

// VTK point k of a cell is element node vtkLagrangeHexOrder()[k] (a + 4 b + 16 c).
const std::array<int, 64>& vtkLagrangeHexOrder();

// Fails (nothing at `path`) when an element refers to a node that does not exist,
// or when the file cannot be written.
Status writeModelVtu(const std::string& path, const HexModel& model);

}  // namespace bf::io
