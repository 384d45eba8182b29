// Mesh reading dispatched on the file extension (see mesh_reader.h).
#include "io/mesh_reader.h"

#include <algorithm>
#include <cctype>

#include "io/gifti_io.h"
#include "io/obj_io.h"
#include "io/ply_io.h"

namespace bf::io {
namespace {
bool endsWith(std::string s, const std::string& suffix) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

Result<TriangleMesh> readMesh(const std::string& path) {
  Result<TriangleMesh> mesh = Result<TriangleMesh>::fail("");
  if (endsWith(path, ".ply")) mesh = readPly(path);
  else if (endsWith(path, ".obj")) mesh = readObj(path);
  else if (endsWith(path, ".gii")) mesh = readGiftiSurface(path);
  else return Result<TriangleMesh>::fail(path + ": unknown mesh format (expected .ply, .obj or .surf.gii)");
  if (!mesh) return mesh;
  if (Status s = validateTriangleMesh(*mesh); !s) return Result<TriangleMesh>::fail(path + ": " + s.message());
  if (mesh->triangles.empty()) return Result<TriangleMesh>::fail(path + ": the mesh has no triangles");
  return mesh;
}

}  // namespace bf::io
