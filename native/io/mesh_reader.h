// Reading a triangle mesh by file extension: .ply (ASCII or binary
// little-endian), .obj, .surf.gii / .gii.  The mesh is validated
// (validateTriangleMesh) and messages start with the path.
#pragma once

#include <string>

#include "core/result.h"
#include "surfaces/triangle_mesh.h"

namespace bf::io {

Result<TriangleMesh> readMesh(const std::string& path);

}  // namespace bf::io
