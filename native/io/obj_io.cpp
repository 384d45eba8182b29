// Wavefront OBJ reading and writing of triangle meshes (see obj_io.h).
#include "io/obj_io.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "io/file_io.h"

namespace bf::io {

Result<TriangleMesh> parseObj(const std::string& text, const std::string& name) {
  TriangleMesh mesh;
  size_t pos = 0;
  int lineNo = 0;
  std::string line;
  // Faces may reference vertices defined later in the file: check ranges at the end,
  // remembering the line of each face.
  std::vector<int> faceLine;
  std::vector<int> corners;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    line.assign(text, pos, end - pos);
    pos = end + 1;
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string at = name + ": line " + std::to_string(lineNo) + ": ";
    const char* s = line.c_str();
    while (*s == ' ' || *s == '\t') ++s;
    if (s[0] == 'v' && (s[1] == ' ' || s[1] == '\t')) {
      s += 2;
      double xyz[3];
      for (double& c : xyz) {
        char* e = nullptr;
        c = std::strtod(s, &e);
        if (e == s) return Result<TriangleMesh>::fail(at + "vertex needs 3 numbers");
        s = e;
      }
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
        return Result<TriangleMesh>::fail(at + "non-finite vertex coordinate");
      mesh.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
    } else if (s[0] == 'f' && (s[1] == ' ' || s[1] == '\t')) {
      s += 2;
      corners.clear();
      while (true) {
        while (*s == ' ' || *s == '\t') ++s;
        if (*s == '\0' || *s == '#') break;
        char* e = nullptr;
        const long idx = std::strtol(s, &e, 10);
        if (e == s || idx == 0) return Result<TriangleMesh>::fail(at + "bad face corner \"" + std::string(s).substr(0, 16) + "\"");
        s = e;
        while (*s != '\0' && *s != ' ' && *s != '\t') {  // skip "/t/n"
          if (*s != '/' && (*s < '0' || *s > '9') && *s != '-')
            return Result<TriangleMesh>::fail(at + "bad face corner");
          ++s;
        }
        // Negative indices count back from the last vertex defined so far.
        const long resolved = idx > 0 ? idx - 1 : static_cast<long>(mesh.vertices.size()) + idx;
        if (resolved < 0)
          return Result<TriangleMesh>::fail(at + "face corner " + std::to_string(idx) + " out of range (" +
                                            std::to_string(mesh.vertices.size()) + " vertices so far)");
        corners.push_back(static_cast<int>(resolved));
      }
      if (corners.size() < 3)
        return Result<TriangleMesh>::fail(at + "face has " + std::to_string(corners.size()) + " corners (at least 3 needed)");
      for (size_t k = 1; k + 1 < corners.size(); ++k) {
        if (corners[0] == corners[k] || corners[k] == corners[k + 1] || corners[0] == corners[k + 1])
          return Result<TriangleMesh>::fail(at + "face repeats a vertex");
        mesh.triangles.push_back({corners[0], corners[k], corners[k + 1]});
        faceLine.push_back(lineNo);
      }
    }
  }
  const int nv = static_cast<int>(mesh.vertices.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int c : mesh.triangles[t])
      if (c >= nv)
        return Result<TriangleMesh>::fail(name + ": line " + std::to_string(faceLine[t]) + ": face corner " +
                                          std::to_string(c + 1) + " out of range (" + std::to_string(nv) + " vertices)");
  if (mesh.triangles.empty()) return Result<TriangleMesh>::fail(name + ": no faces (\"f\" lines)");
  return mesh;
}

Result<TriangleMesh> readObj(const std::string& path) {
  auto text = readTextFile(path);
  if (!text) return Result<TriangleMesh>::fail(text.message());
  return parseObj(*text, path);
}

Status writeObjMesh(const std::string& path, const TriangleMesh& mesh) {
  std::string out = "# BrainForest\n";
  char buf[128];
  for (const auto& v : mesh.vertices) {
    std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", v.x(), v.y(), v.z());
    out += buf;
  }
  for (const auto& t : mesh.triangles) {
    std::snprintf(buf, sizeof buf, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    out += buf;
  }
  return writeFileAtomic(path, out);
}

}  // namespace bf::io
