// Wavefront OBJ meshes: reading "v" and "f" records (other records are
// skipped), writing "v" and "f" only.  Face corners may be "i", "i/t",
// "i//n" or "i/t/n", 1-based or negative (relative to the last vertex);
// polygons are split into a fan from their first corner.  Errors name the
// file, line and problem, e.g. "mesh.obj: line 12: face corner 9 out of range (8 vertices)".
#pragma once

#include <string>

#include "core/result.h"
#include "surfaces/triangle_mesh.h"

namespace bf::io {

Result<TriangleMesh> readObj(const std::string& path);
Result<TriangleMesh> parseObj(const std::string& text, const std::string& name);
// "v x y z" with 17 significant digits and "f a b c" (1-based).  Atomic.
Status writeObjMesh(const std::string& path, const TriangleMesh& mesh);

}  // namespace bf::io
