// PLY meshes (Turk's polygon file format): reading ASCII and binary
// little-endian files, writing binary little-endian with per-vertex data.
//
// Reading: the "vertex" element must have x, y, z (any numeric type; other
// vertex properties are skipped), the "face" element a list property named
// vertex_indices or vertex_index; polygons with more than 3 corners are split
// into a fan from their first corner; other elements are skipped.  Errors name
// the file, the header or body line (ASCII) or the element (binary), and the
// problem, e.g. "mesh.ply: line 14: face 2: vertex index 9 out of range (8 vertices)".
#pragma once

#include <string>
#include <vector>

#include "core/result.h"
#include "io/vertex_data.h"
#include "surfaces/triangle_mesh.h"

namespace bf::io {

Result<TriangleMesh> readPly(const std::string& path);
// Parses PLY bytes; `name` is used in messages.
Result<TriangleMesh> parsePly(const std::string& bytes, const std::string& name);

// Binary little-endian: float x, y, z, then each array as float (int for
// integer arrays), then "face" with "list uchar int vertex_indices".  Atomic.
Status writePlyWithVertexData(const std::string& path, const TriangleMesh& mesh,
                              const std::vector<NamedVertexArray>& arrays);

}  // namespace bf::io
